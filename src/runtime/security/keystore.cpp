#include "cotrack/runtime/security/keystore.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstring>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include "cotrack/error.hpp"
#include "cotrack/runtime/security/openssl.hpp"

namespace cotrack::runtime::security {
namespace {

constexpr const char* kIdentityCa = "identity_ca.cert.pem";
constexpr const char* kPermissionsCa = "permissions_ca.cert.pem";
constexpr const char* kIdentityCaKey = "identity_ca.key.pem";
constexpr const char* kPermissionsCaKey = "permissions_ca.key.pem";
constexpr const char* kEnclaveFiles[] = {"cert.pem", "key.pem", kIdentityCa, kPermissionsCa, "governance.p7s",
                                         "permissions.p7s"};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out.flush()) throw std::runtime_error("cannot write " + p.string());
}

std::string without_cr(std::string s) {
  s.erase(std::remove(s.begin(), s.end(), '\r'), s.end());
  return s;
}

/// "2026-12-21T21:40:00" (UTC) `days` from now.
std::string iso_utc(double days) {
  const auto t = std::chrono::system_clock::now() + std::chrono::seconds(static_cast<long long>(days * 86400));
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  ::gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

unsigned long long random_serial() {
  std::random_device rd;
  return ((static_cast<unsigned long long>(rd()) << 31) ^ rd()) | 1ULL;
}

bool is_keystore(const fs::path& k) {
  std::error_code ec;
  return fs::is_regular_file(k / "public" / kIdentityCa, ec) && fs::is_regular_file(k / "public" / kPermissionsCa, ec) &&
         fs::is_regular_file(k / "private" / kIdentityCaKey, ec) &&
         fs::is_regular_file(k / "private" / kPermissionsCaKey, ec) &&
         fs::is_regular_file(k / "enclaves" / "governance.p7s", ec);
}

void require_keystore(const fs::path& k) {
  if (!is_keystore(k))
    throw InputError({k.string(), 0, ""}, "not a keystore (no public/identity_ca.cert.pem, public/permissions_ca.cert.pem, "
                                          "private/*_ca.key.pem and enclaves/governance.p7s): make one with "
                                          "`cotrack security init`");
}

/// A sibling temporary folder of `target` that removes itself unless released.
class Staging {
 public:
  explicit Staging(const fs::path& target) : target_(fs::absolute(target).lexically_normal()) {
    if (target_.filename().empty()) target_ = target_.parent_path();
    std::error_code ec;
    fs::create_directories(target_.parent_path(), ec);
    std::string pattern = (target_.parent_path() / ("." + target_.filename().string() + ".tmp-XXXXXX")).string();
    if (!::mkdtemp(pattern.data()))
      throw InputError({target.string(), 0, ""}, "cannot create a folder beside it: " + std::string(std::strerror(errno)));
    dir_ = pattern;
  }
  ~Staging() {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  Staging(const Staging&) = delete;
  Staging& operator=(const Staging&) = delete;
  const fs::path& dir() const { return dir_; }

  /// The staged folder becomes the target (which must not exist or be an empty folder).
  void commit_new() {
    std::error_code ec;
    if (fs::is_directory(target_, ec)) fs::remove(target_, ec);  // empty (checked before)
    fs::rename(dir_, target_);
    dir_.clear();
  }
  /// The staged folder and the target change places at once; the old one is then removed.
  void commit_exchange() {
    if (::renameat2(AT_FDCWD, dir_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
      // No atomic exchange on this file system: two renames.
      const fs::path old = dir_.string() + ".old";
      fs::rename(target_, old);
      fs::rename(dir_, target_);
      dir_ = old;
    }
    // dir_ now holds the old keystore: the destructor removes it.
  }

 private:
  fs::path target_, dir_;
};

void make_private_dir(const fs::path& p) {
  fs::create_directories(p);
  fs::permissions(p, fs::perms::owner_all, fs::perm_options::replace);
}

struct Cas {
  fs::path identity_cert, identity_key, permissions_cert, permissions_key;
  explicit Cas(const fs::path& k)
      : identity_cert(k / "public" / kIdentityCa),
        identity_key(k / "private" / kIdentityCaKey),
        permissions_cert(k / "public" / kPermissionsCa),
        permissions_key(k / "private" / kPermissionsCaKey) {}
};

/// New CAs and a signed governance in keystore `k`.
void make_cas_and_governance(const fs::path& k, const KeystoreOptions& o, const std::string& governance) {
  fs::create_directories(k / "public");
  make_private_dir(k / "private");
  fs::create_directories(k / "enclaves");
  const Cas ca(k);
  openssl::make_key(ca.identity_key);
  openssl::make_ca(ca.identity_key, ca.identity_cert, "cotrack identity CA", o.days);
  openssl::make_key(ca.permissions_key);
  openssl::make_ca(ca.permissions_key, ca.permissions_cert, "cotrack permissions CA", o.days);
  write_text(k / "enclaves" / "governance.xml", governance);
  openssl::smime_sign(ca.permissions_cert, ca.permissions_key, k / "enclaves" / "governance.xml",
                      k / "enclaves" / "governance.p7s");
}

/// The enclave's copies of the CAs' certificates and of the signed governance.
void copy_public_files(const fs::path& k, const fs::path& dir) {
  const auto over = fs::copy_options::overwrite_existing;
  fs::copy_file(k / "public" / kIdentityCa, dir / kIdentityCa, over);
  fs::copy_file(k / "public" / kPermissionsCa, dir / kPermissionsCa, over);
  fs::copy_file(k / "enclaves" / "governance.p7s", dir / "governance.p7s", over);
}

void sign_permissions(const fs::path& k, const fs::path& dir) {
  const Cas ca(k);
  openssl::smime_sign(ca.permissions_cert, ca.permissions_key, dir / "permissions.xml", dir / "permissions.p7s");
}

void write_permissions(const fs::path& k, const fs::path& dir, const Grant& g, const KeystoreOptions& o) {
  write_text(dir / "permissions.xml", permissions_xml(g, iso_utc(-1), iso_utc(o.days)));
  sign_permissions(k, dir);
}

void issue(const fs::path& k, const fs::path& dir, const std::string& enclave, const KeystoreOptions& o, bool new_key) {
  const Cas ca(k);
  if (new_key) openssl::make_key(dir / "key.pem");
  openssl::issue_cert(ca.identity_cert, ca.identity_key, dir / "key.pem", dir / "cert.pem", enclave, o.days,
                      random_serial());
}

void create_enclave(const fs::path& k, const Grant& g, const KeystoreOptions& o) {
  const fs::path dir = enclave_dir(k, g.enclave);
  make_private_dir(dir);  // it holds the key
  issue(k, dir, g.enclave, o, true);
  copy_public_files(k, dir);
  write_permissions(k, dir, g, o);
}

void check_names(const std::vector<Grant>& grants, const fs::path& keystore) {
  for (const Grant& g : grants)
    if (!is_valid_enclave(g.enclave) || g.enclave == "/")
      throw InputError({keystore.string(), 0, ""}, "'" + g.enclave + "' is not an enclave name");
}

bool governance_signs_only(const fs::path& k) {
  return read_text(k / "enclaves" / "governance.xml").find("ENCRYPT") == std::string::npos;
}

}  // namespace

fs::path enclave_dir(const fs::path& keystore, const std::string& enclave) {
  std::string rel = enclave;
  while (!rel.empty() && rel.front() == '/') rel.erase(0, 1);
  return rel.empty() ? keystore / "enclaves" : keystore / "enclaves" / rel;
}

std::vector<std::string> list_enclaves(const fs::path& keystore) {
  std::vector<std::string> out;
  const fs::path root = keystore / "enclaves";
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  for (auto it = fs::recursive_directory_iterator(root, ec); it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (it->is_regular_file() && it->path().filename() == "key.pem")
      out.push_back("/" + it->path().parent_path().lexically_relative(root).generic_string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

KeystoreChange init_keystore(const fs::path& keystore, const std::vector<Grant>& grants, const KeystoreOptions& o) {
  std::error_code ec;
  if (fs::exists(keystore, ec) && !(fs::is_directory(keystore, ec) && fs::is_empty(keystore, ec)))
    throw InputError({keystore.string(), 0, ""}, "exists and is not an empty folder: a keystore is never overwritten "
                                                 "(change it with `cotrack security add-robot` or `revoke`)");
  if (!(o.days >= 1)) throw InputError({"--days", 0, ""}, "expected a positive number of days");
  check_names(grants, keystore);
  Staging staging(keystore);
  const fs::path k = staging.dir();
  fs::permissions(k, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                         fs::perms::others_exec,
                  fs::perm_options::replace);
  make_cas_and_governance(k, o, governance_xml(o.sign_only));
  KeystoreChange change;
  for (const Grant& g : grants) {
    create_enclave(k, g, o);
    change.created.push_back(g.enclave);
  }
  staging.commit_new();
  return change;
}

KeystoreChange update_keystore(const fs::path& keystore, const std::vector<Grant>& grants, const KeystoreOptions& o) {
  require_keystore(keystore);
  check_names(grants, keystore);
  Staging staging(keystore);
  const fs::path k = staging.dir();
  fs::copy(keystore, k, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  KeystoreChange change;
  for (const Grant& g : grants) {
    const fs::path dir = enclave_dir(k, g.enclave);
    std::error_code ec;
    if (!fs::is_regular_file(dir / "key.pem", ec)) {
      create_enclave(k, g, o);
      change.created.push_back(g.enclave);
      continue;
    }
    std::optional<Grant> had;
    try {
      if (fs::is_regular_file(dir / "permissions.xml", ec))
        had = grant_of_permissions_xml(read_text(dir / "permissions.xml"), (dir / "permissions.xml").string());
    } catch (const InputError&) {
    }
    if (had && *had == g) {
      change.unchanged.push_back(g.enclave);
      continue;
    }
    write_permissions(k, dir, g, o);
    change.updated.push_back(g.enclave);
  }
  if (change.created.empty() && change.updated.empty()) return change;  // nothing to put in place
  staging.commit_exchange();
  return change;
}

KeystoreChange revoke_enclaves(const fs::path& keystore, const std::vector<std::string>& enclaves,
                               const KeystoreOptions& o) {
  require_keystore(keystore);
  const std::vector<std::string> present = list_enclaves(keystore);
  for (const std::string& e : enclaves)
    if (std::find(present.begin(), present.end(), e) == present.end())
      throw InputError({keystore.string(), 0, ""}, "no enclave " + e + " to revoke (it has " +
                                                       std::to_string(present.size()) + "; see `cotrack security check`)");
  Staging staging(keystore);
  const fs::path k = staging.dir();
  fs::copy(keystore, k, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  KeystoreChange change;
  for (const std::string& e : enclaves) {
    fs::remove_all(enclave_dir(k, e));
    change.removed.push_back(e);
  }
  // New CAs: whatever the revoked enclaves hold no longer verifies against them.
  const std::string governance = read_text(k / "enclaves" / "governance.xml");
  KeystoreOptions ko = o;
  ko.sign_only = governance_signs_only(k);
  for (const char* f : {kIdentityCa, kPermissionsCa}) fs::remove(k / "public" / f);
  for (const char* f : {kIdentityCaKey, kPermissionsCaKey}) fs::remove(k / "private" / f);
  make_cas_and_governance(k, ko, governance);
  for (const std::string& e : list_enclaves(k)) {
    const fs::path dir = enclave_dir(k, e);
    issue(k, dir, e, ko, false);
    copy_public_files(k, dir);
    if (fs::is_regular_file(dir / "permissions.xml")) sign_permissions(k, dir);
    change.updated.push_back(e);
  }
  staging.commit_exchange();
  return change;
}

bool KeystoreCheck::ok() const {
  if (!problems.empty()) return false;
  for (const EnclaveCheck& e : enclaves)
    if (!e.problems.empty()) return false;
  return true;
}

KeystoreCheck check_keystore(const fs::path& keystore) {
  require_keystore(keystore);
  KeystoreCheck out;
  const Cas ca(keystore);
  const fs::path gov = keystore / "enclaves" / "governance.p7s";
  std::string why;
  if (const auto ca_problem = openssl::verify_cert(ca.identity_cert, ca.identity_cert); !ca_problem.empty())
    out.problems.push_back("public/identity_ca.cert.pem: " + ca_problem);
  if (const auto ca_problem = openssl::verify_cert(ca.permissions_cert, ca.permissions_cert); !ca_problem.empty())
    out.problems.push_back("public/permissions_ca.cert.pem: " + ca_problem);
  const std::optional<std::string> governance = openssl::smime_verify(ca.permissions_cert, gov, &why);
  if (!governance) out.problems.push_back("enclaves/governance.p7s: " + why);
  out.protection = governance ? (without_cr(*governance).find("ENCRYPT") != std::string::npos ? "encrypt" : "sign")
                              : "unknown";
  const std::string identity_ca = read_text(ca.identity_cert), permissions_ca = read_text(ca.permissions_cert),
                    governance_p7s = read_text(gov);
  for (const std::string& e : list_enclaves(keystore)) {
    EnclaveCheck c;
    c.enclave = e;
    c.grant.enclave = e;
    const fs::path dir = enclave_dir(keystore, e);
    bool files = true;
    for (const char* f : kEnclaveFiles)
      if (!fs::is_regular_file(dir / f)) c.problems.push_back(std::string(f) + " missing"), files = false;
    if (!files) {
      out.enclaves.push_back(std::move(c));
      continue;
    }
    if (read_text(dir / kIdentityCa) != identity_ca) c.problems.push_back("identity_ca.cert.pem is not the keystore's");
    if (read_text(dir / kPermissionsCa) != permissions_ca)
      c.problems.push_back("permissions_ca.cert.pem is not the keystore's");
    if (read_text(dir / "governance.p7s") != governance_p7s) c.problems.push_back("governance.p7s is not the keystore's");
    if (const std::string p = openssl::verify_cert(ca.identity_cert, dir / "cert.pem"); !p.empty())
      c.problems.push_back("cert.pem: " + p);
    const std::string subject = openssl::cert_subject(dir / "cert.pem");
    if (subject != "CN=" + e) c.problems.push_back("cert.pem's subject is " + subject + ", not CN=" + e);
    c.not_after = openssl::cert_not_after(dir / "cert.pem");
    const std::optional<std::string> signed_permissions =
        openssl::smime_verify(ca.permissions_cert, dir / "permissions.p7s", &why);
    if (!signed_permissions) {
      c.problems.push_back("permissions.p7s: " + why);
    } else {
      const std::string text = without_cr(*signed_permissions);
      try {
        c.grant = grant_of_permissions_xml(text, (dir / "permissions.p7s").string());
      } catch (const InputError& err) {
        c.problems.push_back(err.what());
      }
      const std::string subject_name(xml_element(text, "subject_name"));
      if (subject_name != subject) c.problems.push_back("permissions.p7s is for " + subject_name + ", not " + subject);
      if (fs::is_regular_file(dir / "permissions.xml") && without_cr(read_text(dir / "permissions.xml")) != text)
        c.problems.push_back("permissions.xml differs from what permissions.p7s signs");
    }
    out.enclaves.push_back(std::move(c));
  }
  return out;
}

std::string check_table(const KeystoreCheck& check) {
  std::size_t w_enclave = 7, w_pub = 7;
  for (const EnclaveCheck& e : check.enclaves) {
    w_enclave = std::max(w_enclave, e.enclave.size());
    for (const std::string& t : e.grant.publish) w_pub = std::max(w_pub, t.size());
  }
  std::string out = fmt::format("{:<{}}  {:<8}  {:<{}}  {}\n", "enclave", w_enclave, "verified", "publish", w_pub,
                                "subscribe");
  out += fmt::format("{:-<{}}  {:-<8}  {:-<{}}  {:-<9}\n", "", w_enclave, "", "", w_pub, "");
  for (const EnclaveCheck& e : check.enclaves) {
    const std::size_t rows = std::max<std::size_t>({1, e.grant.publish.size(), e.grant.subscribe.size()});
    for (std::size_t r = 0; r < rows; ++r) {
      std::string line = fmt::format("{:<{}}  {:<8}  {:<{}}  {}", r == 0 ? e.enclave : "", w_enclave,
                                     r == 0 ? (e.problems.empty() ? "yes" : "NO") : "",
                                     r < e.grant.publish.size() ? e.grant.publish[r] : "", w_pub,
                                     r < e.grant.subscribe.size() ? e.grant.subscribe[r] : "");
      while (!line.empty() && line.back() == ' ') line.pop_back();
      out += line + "\n";
    }
    for (const std::string& p : e.problems) out += fmt::format("{:<{}}  problem: {}\n", "", w_enclave, p);
  }
  return out;
}

}  // namespace cotrack::runtime::security
