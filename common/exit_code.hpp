#pragma once
// The exit status of every dds-swarm process (swarm, swarm-sim, swarm-agent, bench tools).
// One table: the launcher and the tests read children's statuses by these names.

namespace swarm {

enum ExitCode : int {
  kExitOk = 0,           ///< the run (or command) finished
  kExitFailure = 1,      ///< a run failure: a child died, a stall, DDS failure, sim lost
  kExitBadInput = 2,     ///< bad scenario, `--set`, arguments or profile; nothing written
  kExitDuplicateId = 3,  ///< swarm-agent: another live agent already flies this UAV id
  kExitInterrupted = 130,///< SIGINT / SIGTERM: stopped and cleaned up
};

}  // namespace swarm
