#pragma once
// A process's DDS Security from the environment, as ROS 2 reads it (rcl's security.c,
// rmw_dds_common's security.cpp, rmw_cyclonedds's rmw_node.cpp):
//
//   ROS_SECURITY_ENABLE=true          secured; anything else: not (no keystore is read)
//   ROS_SECURITY_KEYSTORE=DIR         the keystore (runtime/security/keystore.hpp)
//   ROS_SECURITY_STRATEGY=Enforce     a missing keystore, enclave folder or file is an error
//                                     (InputError naming it: the CLI exits 2); anything else is
//                                     Permissive: the process then runs unsecured and says so
//   ROS_SECURITY_ENCLAVE_OVERRIDE=E   the enclave whose files are used, whatever --enclave says
//   --enclave E (--ros-args --enclave E)  the process's enclave; cotrack's default per process:
//                                     /cotrack/<ns> for a node, /cotrack/leader, /cotrack/plant, …
//
// The enclave's files are KEYSTORE/enclaves/<E>/{identity_ca.cert.pem, cert.pem, key.pem,
// permissions_ca.cert.pem, governance.p7s, permissions.p7s}, set on the participant as
// Cyclone's dds.sec.auth.*, dds.sec.access.* (file: URIs) with the nine plugin properties
// dds.sec.{auth,access,crypto}.library.{path,init,finalize} (../shared/ros2-wire.md: all nine
// or none).

#include <functional>
#include <string>
#include <string_view>

#include "cotrack/runtime/dds.hpp"

namespace cotrack::runtime::security {

/// Whether ROS_SECURITY_ENABLE asks for security ("true", exactly, as rcl).
bool security_enabled();

/// The participant security of a process whose --enclave is `enclave_option` (empty: not
/// given) and whose own default enclave is `default_enclave`. `notice` hears why a
/// Permissive process runs unsecured. InputError (naming --enclave, the variable or the
/// missing file) otherwise.
ParticipantSecurity resolve_security(std::string_view enclave_option, const std::string& default_enclave,
                                     const std::function<void(const std::string&)>& notice = {});

/// The security properties of the enclave folder `dir` (its six files, which must exist).
std::vector<std::pair<std::string, std::string>> security_properties(const std::string& dir);

}  // namespace cotrack::runtime::security
