#pragma once
// Deserialisation that refuses a bad payload instead of throwing.
//
// The PubSubType::deserialize that fastddsgen 2.3 generates catches fastcdr's
// NotEnoughMemoryException (a truncated payload) and returns false, but lets BadParamException
// through: an encapsulation header that is not CDR (bytes 0-1 other than 00 00 / 00 01) and a
// boolean byte other than 0 or 1 both throw it. Thrown inside DataReader::take_next_sample on
// Fast DDS's listener thread, it ends the process (std::terminate): one malformed sample from a
// faulty or hostile peer would stop the node that reads it. Every reader of the runtime
// deserializes through deserialize_guarded (GuardedType in participant.cpp), so such a sample
// is dropped like a truncated one; found by tests/fuzz/fuzz_cdr.cpp.
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace mav::runtime {

/// `type.deserialize(payload, sample)`, with false for a payload that throws a fastcdr exception.
template <class TopicDataTypeT>
bool deserialize_guarded(TopicDataTypeT& type, eprosima::fastrtps::rtps::SerializedPayload_t* payload,
                         void* sample) {
  try {
    return type.deserialize(payload, sample);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
}

}  // namespace mav::runtime
