#pragma once
// The keystore's cryptography: Debian's `openssl` command, run with an argument vector (no
// shell), its output captured. Every key is EC prime256v1 (DDS Security 9.3.1, as SROS2), every
// signature SHA-256. The one file of cotrack that runs openssl.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cotrack::runtime::security::openssl {

namespace fs = std::filesystem;

/// What one openssl run gave.
struct Result {
  int status = -1;  ///< its exit status (-1: it could not run)
  std::string out, err;
};

/// Runs `openssl args…` (found on PATH), `input` on its stdin.
Result run(const std::vector<std::string>& args, const std::string& input = "");

/// A new private key (PKCS#8 PEM, unencrypted, mode 0600). std::runtime_error on failure.
void make_key(const fs::path& key);
/// A self-signed CA certificate of `key`: CN=`common_name`, basicConstraints critical CA:TRUE,
/// pathlen 1 (as SROS2), valid `days` from a day ago.
void make_ca(const fs::path& key, const fs::path& cert, const std::string& common_name, int days);
/// An end certificate of `key` for CN=`common_name` (an enclave name, slashes and all), signed
/// by the CA, basicConstraints CA:FALSE, valid `days`.
void issue_cert(const fs::path& ca_cert, const fs::path& ca_key, const fs::path& key, const fs::path& cert,
                const std::string& common_name, int days, unsigned long long serial);
/// `in` signed as S/MIME by the CA (clear text, text/plain: `openssl smime -sign -text`), as
/// SROS2's governance.p7s and permissions.p7s.
void smime_sign(const fs::path& ca_cert, const fs::path& ca_key, const fs::path& in, const fs::path& out);

/// Empty if `cert` verifies against `ca` (`openssl verify -CAfile`), else openssl's reason.
std::string verify_cert(const fs::path& ca, const fs::path& cert);
/// The signed content if `p7s` verifies against `ca` (`openssl smime -verify -CAfile`), else
/// nothing and `*why` is openssl's reason.
std::optional<std::string> smime_verify(const fs::path& ca, const fs::path& p7s, std::string* why);
/// The certificate's subject as openssl prints it (RFC 2253: "CN=/cotrack/robot1") and its
/// notAfter ("Dec 21 21:00:00 2036 GMT").
std::string cert_subject(const fs::path& cert);
std::string cert_not_after(const fs::path& cert);

}  // namespace cotrack::runtime::security::openssl
