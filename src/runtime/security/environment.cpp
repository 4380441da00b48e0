#include "cotrack/runtime/security/environment.hpp"

#include <cstdlib>
#include <filesystem>

#include "cotrack/error.hpp"
#include "cotrack/runtime/security/keystore.hpp"
#include "cotrack/runtime/security/policy.hpp"

namespace cotrack::runtime::security {
namespace {

namespace fs = std::filesystem;

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

/// rmw_dds_common's six files, in the order of the properties they fill.
constexpr std::pair<const char*, const char*> kFiles[] = {
    {"dds.sec.auth.identity_ca", "identity_ca.cert.pem"},
    {"dds.sec.auth.identity_certificate", "cert.pem"},
    {"dds.sec.auth.private_key", "key.pem"},
    {"dds.sec.access.permissions_ca", "permissions_ca.cert.pem"},
    {"dds.sec.access.governance", "governance.p7s"},
    {"dds.sec.access.permissions", "permissions.p7s"},
};

}  // namespace

bool security_enabled() { return env("ROS_SECURITY_ENABLE") == "true"; }

std::vector<std::pair<std::string, std::string>> security_properties(const std::string& dir) {
  std::vector<std::pair<std::string, std::string>> p{
      {"dds.sec.auth.library.path", "dds_security_auth"},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.access.library.path", "dds_security_ac"},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.crypto.library.path", "dds_security_crypto"},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
  };
  for (const auto& [property, file] : kFiles) p.emplace_back(property, "file:" + (fs::path(dir) / file).string());
  return p;
}

ParticipantSecurity resolve_security(std::string_view enclave_option, const std::string& default_enclave,
                                     const std::function<void(const std::string&)>& notice) {
  if (!enclave_option.empty() && !is_valid_enclave(enclave_option))
    throw InputError({"--enclave", 0, ""}, "'" + std::string(enclave_option) +
                                               "' is not an enclave name (e.g. /cotrack/robot1: '/' then ROS name "
                                               "tokens)");
  ParticipantSecurity s;
  const bool enabled = security_enabled();
  s.enclave = !enclave_option.empty() ? std::string(enclave_option) : enabled ? default_enclave : "/";
  if (!enabled) return s;
  const bool enforce = env("ROS_SECURITY_STRATEGY") == "Enforce";
  auto refuse = [&](const std::string& where, const std::string& why) {
    if (enforce) throw InputError({where, 0, ""}, why + " (ROS_SECURITY_STRATEGY=Enforce)");
    if (notice) notice(where + ": " + why + ": running unsecured (ROS_SECURITY_STRATEGY is not Enforce)");
    return s;
  };
  const std::string override_enclave = env("ROS_SECURITY_ENCLAVE_OVERRIDE");
  if (!override_enclave.empty() && !is_valid_enclave(override_enclave))
    throw InputError({"ROS_SECURITY_ENCLAVE_OVERRIDE", 0, ""}, "'" + override_enclave + "' is not an enclave name");
  const std::string lookup = override_enclave.empty() ? s.enclave : override_enclave;
  const std::string keystore = env("ROS_SECURITY_KEYSTORE");
  if (keystore.empty())
    return refuse("ROS_SECURITY_KEYSTORE", "not set, and ROS_SECURITY_ENABLE=true asks for a keystore");
  std::error_code ec;
  if (!fs::is_directory(keystore, ec)) return refuse(keystore, "no keystore folder (ROS_SECURITY_KEYSTORE)");
  const fs::path dir = enclave_dir(keystore, lookup);
  if (!fs::is_directory(dir, ec))
    return refuse(dir.string(), "no enclave " + lookup +
                                    " in the keystore (make it with `cotrack security init`; a host of several robots' "
                                    "with `cotrack security add-robot KEYSTORE SCENARIO --nodes-per-process M`)");
  for (const auto& [property, file] : kFiles)
    if (!fs::is_regular_file(dir / file, ec)) return refuse((dir / file).string(), "missing, enclave " + lookup);
  s.secure_root = fs::absolute(dir).string();
  s.properties = security_properties(s.secure_root);
  return s;
}

}  // namespace cotrack::runtime::security
