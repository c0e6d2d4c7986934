#pragma once
// A process's place in the swarm: one DomainParticipant (loopback by default, see
// participant.hpp), one publisher and one subscriber, and readers/writers created with the
// QoS of topics.hpp. Used by swarm-sim and by every agent.

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/rtps/common/Guid.h>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "middleware/participant.hpp"
#include "middleware/topics.hpp"

namespace swarm::middleware {

/// Calls `on_sample` for every valid sample taken from the reader (on Fast DDS's listener
/// thread) and `on_liveliness` when a matched writer's liveliness changes.
template <class T>
class SampleListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)> on_sample;
  std::function<void(const eprosima::fastdds::dds::LivelinessChangedStatus&)> on_liveliness;

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && on_sample) on_sample(sample, info);
    }
  }
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override {
    if (on_liveliness) on_liveliness(s);
  }
};

/// The participant that wrote a sample (all writers of one process share it).
eprosima::fastrtps::rtps::GuidPrefix_t writer_participant(
    const eprosima::fastdds::dds::SampleInfo& info);
/// The participant of a publication handle (e.g. LivelinessChangedStatus).
eprosima::fastrtps::rtps::GuidPrefix_t handle_participant(
    const eprosima::fastdds::dds::InstanceHandle_t& handle);

class DdsNode {
 public:
  /// Creates the participant (throws TransportError) and its publisher and subscriber.
  DdsNode(const std::string& name, const TransportOptions& transport);
  ~DdsNode();  // deletes every entity, then the participant
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  eprosima::fastdds::dds::DomainParticipant& participant() { return *participant_; }
  eprosima::fastrtps::rtps::GuidPrefix_t guid_prefix() const;

  /// Creates a writer of `topic` (default: the topic of `id`) with writer_qos(id, sizing).
  /// Throws on failure.
  eprosima::fastdds::dds::DataWriter* make_writer(TopicId id, const QosSizing& sizing,
                                                  eprosima::fastdds::dds::Topic* topic = nullptr);
  /// Creates a reader of `topic` (default: the topic of `id`) with
  /// reader_qos(id, sizing) and `listener` (which must outlive this node). Throws on failure.
  eprosima::fastdds::dds::DataReader* make_reader(
      TopicId id, const QosSizing& sizing, eprosima::fastdds::dds::DataReaderListener* listener,
      eprosima::fastdds::dds::TopicDescription* topic = nullptr);

  /// Like make_writer, but in a publisher of its own whose Partition QoS is `partitions`
  /// (empty = the default partition): it matches only readers whose subscriber shares one.
  eprosima::fastdds::dds::DataWriter* make_partitioned_writer(
      TopicId id, const QosSizing& sizing, const std::vector<std::string>& partitions,
      eprosima::fastdds::dds::Topic* topic = nullptr);
  /// Like make_reader, but in a subscriber of its own whose Partition QoS is `partitions`.
  eprosima::fastdds::dds::DataReader* make_partitioned_reader(
      TopicId id, const QosSizing& sizing, eprosima::fastdds::dds::DataReaderListener* listener,
      const std::vector<std::string>& partitions,
      eprosima::fastdds::dds::TopicDescription* topic = nullptr);
  /// Replaces the partitions of `writer`'s publisher (a make_partitioned_writer writer): the
  /// writer is re-announced and matches/unmatches readers asynchronously. Throws on failure.
  void set_partitions(eprosima::fastdds::dds::DataWriter& writer,
                      const std::vector<std::string>& partitions);

 private:
  ParticipantPtr participant_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  // Publisher of each make_partitioned_writer writer (DataWriter::get_publisher is const).
  std::map<const eprosima::fastdds::dds::DataWriter*, eprosima::fastdds::dds::Publisher*>
      partitioned_publishers_;
};

}  // namespace swarm::middleware
