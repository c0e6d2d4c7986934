#include "agent/dds_node.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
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

}  // namespace swarm::middleware
