#include "sim/telemetry.hpp"

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <stdexcept>

#include "idl/swarm_msgs.h"
#include "middleware/conversions.hpp"
#include "middleware/topics.hpp"

namespace swarm::middleware {

namespace fdds = eprosima::fastdds::dds;

TelemetryWriter::TelemetryWriter(fdds::DomainParticipant& participant, const Scenario& scenario,
                                 std::uint64_t run_id, RunMode mode)
    : participant_(participant), run_id_(run_id), num_ticks_(scenario.params.num_steps() + 1) {
  const QosSizing sizing{1, mode, 0};
  fdds::Topic* topic = get_topic(participant, TopicId::kTelemetry, sizing);
  publisher_ = participant.create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher_ == nullptr) throw std::runtime_error("cannot create the telemetry publisher");
  fdds::DataWriterQos qos = writer_qos(TopicId::kTelemetry, sizing);
  // Asynchronous: write() never sends from the tick loop's thread (see the header).
  qos.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
  writer_ = publisher_->create_datawriter(topic, qos);
  if (writer_ == nullptr) {
    participant.delete_publisher(publisher_);
    throw std::runtime_error("cannot create the telemetry writer");
  }
}

TelemetryWriter::~TelemetryWriter() {
  publisher_->delete_datawriter(writer_);
  participant_.delete_publisher(publisher_);
}

bool TelemetryWriter::offer(const TickRecord& record, bool last_tick) {
  const auto now = std::chrono::steady_clock::now();
  const bool due = !any_written_ || last_tick ||
                   std::chrono::duration<double>(now - last_write_).count() >= kTelemetryPeriodS;
  if (!due) return false;
  fdds::PublicationMatchedStatus matched;
  if (writer_->get_publication_matched_status(matched) != ReturnCode_t::RETCODE_OK ||
      matched.current_count == 0) {
    return false;  // no monitor: nothing to build (a monitor that comes gets the next due tick)
  }
  msgs::Telemetry sample;
  sample.run_id(run_id_);
  sample.tick(record.k);
  sample.t(record.t);
  sample.num_ticks(num_ticks_);
  std::vector<msgs::TelemetryUav>& uavs = sample.uavs();
  uavs.resize(record.uavs.size());
  for (std::size_t i = 0; i < record.uavs.size(); ++i) {
    const UavTickRecord& r = record.uavs[i];
    msgs::TelemetryUav& u = uavs[i];
    u.uav_id(r.id);
    u.rx(r.x(kRx));
    u.ry(r.x(kRy));
    u.rz(r.x(kRz));
    u.theta(r.x(kTheta));
    u.gamma_x(r.gamma.x());
    u.gamma_y(r.gamma.y());
    u.assigned_target(r.target_index);
    u.status(to_msg(r.status));
    u.failsafe(r.failsafe);
  }
  writer_->write(&sample);
  last_write_ = now;
  any_written_ = true;
  ++written_;
  return true;
}

}  // namespace swarm::middleware
