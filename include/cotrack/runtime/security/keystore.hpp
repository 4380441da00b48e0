#pragma once
// A DDS Security keystore in SROS2's layout (ros2/sros2 keystore/_keystore.py, _enclave.py):
//
//   KEYSTORE/public/identity_ca.cert.pem      the identity CA: signs each enclave's certificate
//   KEYSTORE/public/permissions_ca.cert.pem   the permissions CA: signs governance and permissions
//   KEYSTORE/private/identity_ca.key.pem      their keys (0600, in a 0700 folder): keep them off
//   KEYSTORE/private/permissions_ca.key.pem     the robots
//   KEYSTORE/enclaves/governance.xml, governance.p7s
//   KEYSTORE/enclaves/<enclave>/cert.pem, key.pem, identity_ca.cert.pem, permissions_ca.cert.pem,
//                               governance.p7s, permissions.xml, permissions.p7s
//
// SROS2 makes one CA and links both public names to it, and links the enclave's CA
// certificates and governance to the keystore's; cotrack makes two CAs and copies the public
// files into each enclave, so that an enclave's folder alone is what a robot needs.
//
// Every change is staged: written into a sibling temporary folder and put in place by one
// rename (an exchange with the old keystore for a change), so a failure leaves the keystore
// as it was and nothing half-written.

#include <filesystem>
#include <string>
#include <vector>

#include "cotrack/runtime/security/policy.hpp"

namespace cotrack::runtime::security {

namespace fs = std::filesystem;

struct KeystoreOptions {
  bool sign_only = false;  ///< governance: SIGN instead of ENCRYPT
  int days = 3650;         ///< validity of the CAs, certificates and permissions (SROS2: 10 years)
};

/// What a change did, enclave names in order.
struct KeystoreChange {
  std::vector<std::string> created;    ///< new key and certificate
  std::vector<std::string> updated;    ///< permissions re-signed (or certificate re-issued)
  std::vector<std::string> unchanged;
  std::vector<std::string> removed;
};

/// The folder of `enclave` ("/cotrack/robot1" → KEYSTORE/enclaves/cotrack/robot1).
fs::path enclave_dir(const fs::path& keystore, const std::string& enclave);
/// The enclaves of a keystore: every folder under enclaves/ with a key.pem, sorted.
std::vector<std::string> list_enclaves(const fs::path& keystore);

/// Creates a keystore with an enclave per grant. InputError (naming KEYSTORE) if it exists
/// and is not an empty folder, or an enclave name is invalid.
KeystoreChange init_keystore(const fs::path& keystore, const std::vector<Grant>& grants, const KeystoreOptions& o);

/// Brings a keystore to `grants`: a new enclave gets a key and certificate; an enclave whose
/// permissions differ gets them rewritten and re-signed; the rest is left. Enclaves not in
/// `grants` stay (listed neither as created nor updated). InputError if it is not a keystore.
KeystoreChange update_keystore(const fs::path& keystore, const std::vector<Grant>& grants, const KeystoreOptions& o);

/// Revokes `enclaves`: removes them, then makes new identity and permissions CAs, re-issues
/// every other enclave's certificate (its key kept) and re-signs the governance and every
/// permissions document — so the revoked files no longer authenticate anywhere the new
/// enclaves are installed. InputError naming an enclave that is not in the keystore.
KeystoreChange revoke_enclaves(const fs::path& keystore, const std::vector<std::string>& enclaves,
                               const KeystoreOptions& o);

/// One enclave as `cotrack security check` finds it.
struct EnclaveCheck {
  std::string enclave;
  Grant grant;                  ///< from its verified permissions.p7s
  std::string not_after;        ///< its certificate's
  std::vector<std::string> problems;  ///< empty: every file present and verified
};
struct KeystoreCheck {
  std::string protection;  ///< "encrypt" or "sign" (the governance's data protection)
  std::vector<std::string> problems;  ///< of the keystore itself (CAs, governance)
  std::vector<EnclaveCheck> enclaves;
  bool ok() const;
};

/// Verifies a keystore: the CAs, the signed governance, and per enclave its files, its
/// certificate against the identity CA, its CN against its name and its permissions' subject,
/// its governance and permissions against the permissions CA, permissions.xml against what
/// is signed. InputError if KEYSTORE is not a keystore at all.
KeystoreCheck check_keystore(const fs::path& keystore);

/// The check as a table: enclave, verified, publish, subscribe (one topic per line).
std::string check_table(const KeystoreCheck& check);

}  // namespace cotrack::runtime::security
