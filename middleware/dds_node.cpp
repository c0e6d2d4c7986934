#include "middleware/dds_node.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <stdexcept>

namespace swarm::middleware {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GuidPrefix_t;

GuidPrefix_t writer_participant(const fdds::SampleInfo& info) {
  return info.sample_identity.writer_guid().guidPrefix;
}

GuidPrefix_t handle_participant(const fdds::InstanceHandle_t& handle) {
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::iHandle2GUID(guid, handle);
  return guid.guidPrefix;
}

DdsNode::DdsNode(const std::string& name, const TransportOptions& transport)
    : participant_(create_participant(name, transport)) {
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw std::runtime_error("could not create DDS publisher/subscriber");
  }
}

DdsNode::~DdsNode() = default;  // ParticipantDeleter: delete_contained_entities first

GuidPrefix_t DdsNode::guid_prefix() const { return participant_->guid().guidPrefix; }

fdds::DataWriter* DdsNode::make_writer(TopicId id, const QosSizing& sizing, fdds::Topic* topic) {
  if (topic == nullptr) topic = get_topic(*participant_, id, sizing);
  fdds::DataWriter* w = publisher_->create_datawriter(topic, writer_qos(id, sizing));
  if (w == nullptr) throw std::runtime_error(std::string("could not create writer for ") + topic_name(id));
  return w;
}

fdds::DataReader* DdsNode::make_reader(TopicId id, const QosSizing& sizing,
                                       fdds::DataReaderListener* listener,
                                       fdds::TopicDescription* topic) {
  if (topic == nullptr) topic = get_topic(*participant_, id, sizing);
  fdds::DataReader* r = subscriber_->create_datareader(topic, reader_qos(id, sizing), listener,
                                                       fdds::StatusMask::all());
  if (r == nullptr) throw std::runtime_error(std::string("could not create reader for ") + topic_name(id));
  return r;
}

namespace {
fdds::PartitionQosPolicy partition_policy(const std::vector<std::string>& partitions) {
  fdds::PartitionQosPolicy policy;
  for (const std::string& name : partitions) policy.push_back(name.c_str());
  return policy;
}
}  // namespace

fdds::DataWriter* DdsNode::make_partitioned_writer(TopicId id, const QosSizing& sizing,
                                                   const std::vector<std::string>& partitions,
                                                   fdds::Topic* topic) {
  fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
  qos.partition(partition_policy(partitions));
  fdds::Publisher* publisher = participant_->create_publisher(qos);
  if (publisher == nullptr) throw std::runtime_error("could not create a partitioned publisher");
  if (topic == nullptr) topic = get_topic(*participant_, id, sizing);
  fdds::DataWriter* w = publisher->create_datawriter(topic, writer_qos(id, sizing));
  if (w == nullptr) throw std::runtime_error(std::string("could not create writer for ") + topic_name(id));
  partitioned_publishers_[w] = publisher;
  return w;
}

fdds::DataReader* DdsNode::make_partitioned_reader(TopicId id, const QosSizing& sizing,
                                                   fdds::DataReaderListener* listener,
                                                   const std::vector<std::string>& partitions,
                                                   fdds::TopicDescription* topic) {
  fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  qos.partition(partition_policy(partitions));
  fdds::Subscriber* subscriber = participant_->create_subscriber(qos);
  if (subscriber == nullptr) throw std::runtime_error("could not create a partitioned subscriber");
  if (topic == nullptr) topic = get_topic(*participant_, id, sizing);
  fdds::DataReader* r = subscriber->create_datareader(topic, reader_qos(id, sizing), listener,
                                                      fdds::StatusMask::all());
  if (r == nullptr) throw std::runtime_error(std::string("could not create reader for ") + topic_name(id));
  return r;
}

void DdsNode::set_partitions(fdds::DataWriter& writer, const std::vector<std::string>& partitions) {
  const auto it = partitioned_publishers_.find(&writer);
  if (it == partitioned_publishers_.end()) {
    throw std::logic_error("set_partitions: not a writer of make_partitioned_writer");
  }
  fdds::Publisher* publisher = it->second;
  fdds::PublisherQos qos = publisher->get_qos();
  qos.partition(partition_policy(partitions));
  if (publisher->set_qos(qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("could not change the partitions of a " +
                             writer.get_topic()->get_name() + " writer");
  }
}

}  // namespace swarm::middleware
