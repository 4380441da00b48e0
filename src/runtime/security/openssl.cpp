#include "cotrack/runtime/security/openssl.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <stdexcept>

namespace cotrack::runtime::security::openssl {
namespace {

std::string first_line(const std::string& text) {
  std::string s = text.substr(0, text.find('\n'));
  return s.empty() ? text : s;
}

void check(const Result& r, const std::string& what) {
  if (r.status != 0)
    throw std::runtime_error("openssl cannot " + what + ": " +
                             (r.err.empty() ? "exit status " + std::to_string(r.status) : first_line(r.err)));
}

/// An openssl configuration with the one extension section `name` holds (no system config read).
fs::path write_config(const fs::path& dir, const std::string& extensions) {
  const fs::path conf = dir / ".openssl.cnf";
  std::ofstream out(conf);
  out << "[req]\ndistinguished_name = dn\nprompt = no\n[dn]\n[ext]\n" << extensions;
  if (!out.flush()) throw std::runtime_error("cannot write " + conf.string());
  return conf;
}

/// openssl's -subj for one CN, its '/' escaped (an enclave name has them).
std::string subject(const std::string& cn) {
  std::string s = "/CN=";
  for (const char c : cn) {
    if (c == '/' || c == '\\' || c == '+' || c == ',' || c == '=') s += '\\';
    s += c;
  }
  return s;
}

}  // namespace

Result run(const std::vector<std::string>& args, const std::string& input) {
  Result r;
  int in[2], out[2], err[2];
  if (::pipe2(in, O_CLOEXEC) != 0) return r;
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0) return r;
  std::vector<std::string> argv_s{"openssl"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return r;
  if (pid == 0) {
    ::dup2(in[0], 0);
    ::dup2(out[1], 1);
    ::dup2(err[1], 2);
    ::execvp("openssl", argv.data());
    ::_exit(127);
  }
  ::close(in[0]);
  ::close(out[1]);
  ::close(err[1]);
  // openssl reads its small input before it writes: write it all, then read both outputs.
  {
    const struct sigaction ignore{};
    struct sigaction old{};
    struct sigaction ign = ignore;
    ign.sa_handler = SIG_IGN;
    ::sigaction(SIGPIPE, &ign, &old);
    std::size_t done = 0;
    while (done < input.size()) {
      const ssize_t n = ::write(in[1], input.data() + done, input.size() - done);
      if (n <= 0 && errno != EINTR) break;
      if (n > 0) done += static_cast<std::size_t>(n);
    }
    ::sigaction(SIGPIPE, &old, nullptr);
  }
  ::close(in[1]);
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open = 2;
  while (open > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open;
      }
    }
  }
  for (const pollfd& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (r.status == 127 && r.err.empty()) r.err = "openssl is not installed (Debian: apt-get install openssl)";
  return r;
}

void make_key(const fs::path& key) {
  check(run({"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-out", key.string()}),
        "make the key " + key.string());
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
}

void make_ca(const fs::path& key, const fs::path& cert, const std::string& common_name, int days) {
  const fs::path conf = write_config(cert.parent_path(),
                                     "basicConstraints = critical, CA:TRUE, pathlen:1\n"
                                     "subjectKeyIdentifier = hash\n");
  const Result r = run({"req", "-config", conf.string(), "-new", "-x509", "-sha256", "-key", key.string(), "-subj",
                        subject(common_name), "-days", std::to_string(days), "-extensions", "ext", "-out",
                        cert.string()});
  fs::remove(conf);
  check(r, "make the CA certificate " + cert.string());
}

void issue_cert(const fs::path& ca_cert, const fs::path& ca_key, const fs::path& key, const fs::path& cert,
                const std::string& common_name, int days, unsigned long long serial) {
  const fs::path conf = write_config(cert.parent_path(), "basicConstraints = CA:FALSE\n");
  const Result csr = run({"req", "-config", conf.string(), "-new", "-key", key.string(), "-subj", subject(common_name)});
  if (csr.status != 0) fs::remove(conf);
  check(csr, "make the certificate request of " + cert.string());
  const Result r = run({"x509", "-req", "-sha256", "-CA", ca_cert.string(), "-CAkey", ca_key.string(), "-set_serial",
                        std::to_string(serial), "-days", std::to_string(days), "-extfile", conf.string(),
                        "-extensions", "ext", "-out", cert.string()},
                       csr.out);
  fs::remove(conf);
  check(r, "sign the certificate " + cert.string());
}

void smime_sign(const fs::path& ca_cert, const fs::path& ca_key, const fs::path& in, const fs::path& out) {
  check(run({"smime", "-sign", "-text", "-md", "sha256", "-in", in.string(), "-signer", ca_cert.string(), "-inkey",
             ca_key.string(), "-out", out.string()}),
        "sign " + in.string());
}

std::string verify_cert(const fs::path& ca, const fs::path& cert) {
  const Result r = run({"verify", "-CAfile", ca.string(), cert.string()});
  if (r.status == 0) return "";
  return first_line(r.err.empty() ? r.out : r.err);
}

std::optional<std::string> smime_verify(const fs::path& ca, const fs::path& p7s, std::string* why) {
  // -purpose any: the signer is the CA itself, whose certificate has no S/MIME key usage.
  const Result r = run({"smime", "-verify", "-text", "-CAfile", ca.string(), "-purpose", "any", "-in", p7s.string()});
  if (r.status == 0) return r.out;
  if (why) *why = first_line(r.err);
  return std::nullopt;
}

std::string cert_subject(const fs::path& cert) {
  const Result r = run({"x509", "-noout", "-subject", "-nameopt", "RFC2253", "-in", cert.string()});
  check(r, "read " + cert.string());
  std::string s = first_line(r.out);
  if (s.starts_with("subject=")) s.erase(0, 8);
  return s;
}

std::string cert_not_after(const fs::path& cert) {
  const Result r = run({"x509", "-noout", "-enddate", "-in", cert.string()});
  check(r, "read " + cert.string());
  std::string s = first_line(r.out);
  if (s.starts_with("notAfter=")) s.erase(0, 9);
  return s;
}

}  // namespace cotrack::runtime::security::openssl
