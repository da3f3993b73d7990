#pragma once
// Conversion between the C++ command types (fsi/commands.hpp) and the wire (fsi/v1/control.proto).
#include "fsi/commands.hpp"
#include "fsi/v1/control.pb.h"

namespace fsi::messages {

void to_proto(const std::vector<FieldSpec>& fields,
              google::protobuf::RepeatedPtrField<v1::FieldSpec>& out);
std::vector<FieldSpec> from_proto(const google::protobuf::RepeatedPtrField<v1::FieldSpec>& in);
// Header of a point set (fields, count, time).
void to_proto(const InterfaceData& data, v1::ExchangeHeader& out);
// Throws PeerFailure if the header is inconsistent (components < 1, duplicate names).
void check_header(const v1::ExchangeHeader& header, const std::string& from);

void to_proto(const AdvanceCommand& command, v1::Advance& out);
AdvanceCommand from_proto(const v1::Advance& in);
void to_proto(const DoneReport& report, v1::Done& out);
DoneReport from_proto(const v1::Done& in);
void to_proto(const CouplingInfo& info, v1::CouplingSummary& out);
CouplingInfo from_proto(const v1::CouplingSummary& in);
v1::Error::Kind to_proto(ErrorKind kind);
ErrorKind from_proto(v1::Error::Kind kind);

// Name of the body ("advance", "done", ...) for messages and logs.
const char* body_name(const v1::Envelope& envelope);

}  // namespace fsi::messages
