// CDR as on the wire: the 4-byte encapsulation header (CDR_LE on this host) then XCDR1 (plain CDR) of the
// @final struct, exactly what Fast DDS's generated PubSubType produces, so that a recording can be decoded by
// any OMG IDL CDR reader from the schema embedded in the file.
#pragma once

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "vdt/msg/reflect.hpp"

namespace vdt::recorder {

class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Serialises sample into out (resized to the exact length).
template <msg::reflect::Struct T>
void serialize_cdr(const T& sample, std::vector<uint8_t>& out) {
  out.resize(T::getCdrSerializedSize(sample) + 4);
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(out.data()), out.size());
  eprosima::fastcdr::Cdr ser(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    ser.serialize_encapsulation();
    sample.serialize(ser);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    throw CdrError(std::string("cannot serialise ") + std::string(msg::reflect::type_name<T>()) + ": " +
                   e.what());
  }
  out.resize(ser.getSerializedDataLength());
}

template <msg::reflect::Struct T>
std::vector<uint8_t> serialize_cdr(const T& sample) {
  std::vector<uint8_t> out;
  serialize_cdr(sample, out);
  return out;
}

// Decodes bytes (with encapsulation header) into out; throws CdrError naming the type when the bytes are cut
// or malformed. Either endianness is accepted, as the header says.
template <msg::reflect::Struct T>
void deserialize_cdr(std::span<const uint8_t> bytes, T& out) {
  if (bytes.size() < 4)
    throw CdrError(std::string(msg::reflect::type_name<T>()) + ": " + std::to_string(bytes.size()) +
                   " bytes, shorter than the CDR encapsulation header");
  if (bytes[0] != 0 || bytes[1] > 1)
    throw CdrError(std::string(msg::reflect::type_name<T>()) + ": encapsulation " + std::to_string(bytes[0]) +
                   "," + std::to_string(bytes[1]) + " is not plain CDR (XCDR1)");
  // FastBuffer wants a mutable pointer but deserialisation only reads it.
  eprosima::fastcdr::FastBuffer buffer(const_cast<char*>(reinterpret_cast<const char*>(bytes.data())),
                                       bytes.size());
  eprosima::fastcdr::Cdr de(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    de.read_encapsulation();
    out.deserialize(de);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    throw CdrError(std::string(msg::reflect::type_name<T>()) + ": malformed CDR (" +
                   std::to_string(bytes.size()) + " bytes): " + e.what());
  }
}

template <msg::reflect::Struct T>
T deserialize_cdr(std::span<const uint8_t> bytes) {
  T out;
  deserialize_cdr(bytes, out);
  return out;
}

}  // namespace vdt::recorder
