// DDS Security end to end (docs/security.md): keystores made by `cotrack security` verified by
// openssl; secured processes on a loopback domain (LoopbackDomain) that refuse an
// unauthenticated writer and a robot writing another robot's topics; Enforce with a missing
// or wrong keystore; a secured fleet equal to the unsecured one.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "cotrack/error.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/security/environment.hpp"
#include "cotrack/runtime/security/keystore.hpp"
#include "cotrack/runtime/security/openssl.hpp"
#include "cotrack/runtime/wire.hpp"
#include "support/child_process.hpp"
#include "support/loopback_dds.hpp"
#include "support/scratch_dir.hpp"
#include "support/text_files.hpp"
#include "support/source_files.hpp"

namespace fs = std::filesystem;
namespace rt = cotrack::runtime;
namespace sec = cotrack::runtime::security;
using cotrack::testing::ChildProcess;
using cotrack::testing::LoopbackDomain;
using cotrack::testing::run_cotrack;
using cotrack::testing::run_child;
using cotrack::testing::slurp;

namespace {

/// A fresh folder for the test, removed afterwards.
using Scratch = cotrack::testing::ScratchDir;

/// Sets (or unsets, for nullptr) an environment variable for the scope.
class Env {
 public:
  Env(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    value ? ::setenv(name, value, 1) : ::unsetenv(name);
  }
  ~Env() { old_ ? ::setenv(name_.c_str(), old_->c_str(), 1) : ::unsetenv(name_.c_str()); }

 private:
  std::string name_;
  std::optional<std::string> old_;
};


using cotrack::testing::kPaperYaml;

/// `cotrack security init` of the paper's fleet into `dir`/keys.
fs::path make_keystore(const fs::path& dir, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"security", "init", (dir / "keys").string(), kPaperYaml};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = run_cotrack(args);
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  return dir / "keys";
}

/// The in-process participant of `enclave` of keystore `keys` (nothing: unsecured).
rt::ParticipantSecurity enclave_security(const fs::path& keys, const std::string& enclave) {
  rt::ParticipantSecurity s;
  s.enclave = enclave;
  s.secure_root = sec::enclave_dir(keys, enclave).string();
  s.properties = sec::security_properties(s.secure_root);
  return s;
}

rt::wire::Twist spin() {
  rt::wire::Twist t;
  t.angular.z = 3.0;  // v = 0, ω = 3: the attack measured in issue 22
  return t;
}

bool verifies(const std::vector<std::string>& openssl_args) { return sec::openssl::run(openssl_args).status == 0; }

}  // namespace

TEST(SecurityKeystore, InitLaysOutSros2sKeystoreAndOpensslVerifiesEveryFile) {
  Scratch d;
  const fs::path k = make_keystore(d.path());
  for (const char* f : {"public/identity_ca.cert.pem", "public/permissions_ca.cert.pem", "private/identity_ca.key.pem",
                        "private/permissions_ca.key.pem", "enclaves/governance.xml", "enclaves/governance.p7s"})
    EXPECT_TRUE(fs::is_regular_file(k / f)) << f;
  EXPECT_EQ(fs::status(k / "private").permissions() & fs::perms::all, fs::perms::owner_all);
  const std::string id_ca = (k / "public/identity_ca.cert.pem").string(),
                    perm_ca = (k / "public/permissions_ca.cert.pem").string();
  EXPECT_TRUE(verifies({"smime", "-verify", "-in", (k / "enclaves/governance.p7s").string(), "-CAfile", perm_ca, "-out",
                        "/dev/null"}));
  for (const char* e : {"robot1", "robot2", "robot3", "robot4", "leader", "plant", "launch", "recorder", "view", "monitor"}) {
    const fs::path dir = k / "enclaves" / "cotrack" / e;
    for (const char* f : {"cert.pem", "key.pem", "identity_ca.cert.pem", "permissions_ca.cert.pem", "governance.p7s",
                          "permissions.xml", "permissions.p7s"})
      EXPECT_TRUE(fs::is_regular_file(dir / f)) << e << "/" << f;
    EXPECT_EQ(fs::status(dir / "key.pem").permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
    EXPECT_TRUE(verifies({"verify", "-CAfile", id_ca, (dir / "cert.pem").string()})) << e;
    // The identity CA does not sign permissions, nor the permissions CA certificates.
    EXPECT_FALSE(verifies({"verify", "-CAfile", perm_ca, (dir / "cert.pem").string()})) << e;
    EXPECT_TRUE(verifies({"smime", "-verify", "-in", (dir / "permissions.p7s").string(), "-CAfile", perm_ca, "-out",
                          "/dev/null"}))
        << e;
    EXPECT_FALSE(verifies({"smime", "-verify", "-in", (dir / "permissions.p7s").string(), "-CAfile", id_ca, "-out",
                           "/dev/null"}))
        << e;
    EXPECT_EQ(sec::openssl::cert_subject(dir / "cert.pem"), std::string("CN=/cotrack/") + e);
  }
  const auto check = run_cotrack({"security", "check", k.string()});
  EXPECT_EQ(check.status, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("/cotrack/robot3"), std::string::npos);
  EXPECT_NE(check.out.find("rt/robot3/cmd_vel"), std::string::npos);
  EXPECT_NE(check.out.find("10 enclaves, governance encrypt, every signature and certificate verified"), std::string::npos)
      << check.out;
}

TEST(SecurityKeystore, SignOnlyGovernanceSignsAndHostsGetTheirEnclaves) {
  Scratch d;
  const fs::path k = make_keystore(d.path(), {"--sign-only", "--nodes-per-process", "2"});
  EXPECT_EQ(slurp(k / "enclaves/governance.xml").find("ENCRYPT"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(k / "enclaves/cotrack/robot1_to_2/permissions.p7s"));
  EXPECT_TRUE(fs::is_regular_file(k / "enclaves/cotrack/robot3_to_4/permissions.p7s"));
  const auto check = run_cotrack({"security", "check", k.string()});
  EXPECT_EQ(check.status, 0) << check.out;
  EXPECT_NE(check.out.find("12 enclaves, governance sign"), std::string::npos) << check.out;
}

TEST(SecurityKeystore, BadInputExitsTwoAndWritesNothing) {
  Scratch d;
  const fs::path k = make_keystore(d.path());
  const std::string before = slurp(k / "enclaves/cotrack/robot1/cert.pem");
  auto siblings = [&] {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(d.path())) n += e.path() != k;
    return n;
  };
  const auto again = run_cotrack({"security", "init", k.string(), kPaperYaml});
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find(k.string()), std::string::npos) << again.err;
  EXPECT_EQ(slurp(k / "enclaves/cotrack/robot1/cert.pem"), before);
  const auto bad_scenario = run_cotrack({"security", "init", (d.path() / "other").string(), (d.path() / "missing.yaml").string()});
  EXPECT_EQ(bad_scenario.status, 2);
  EXPECT_FALSE(fs::exists(d.path() / "other"));
  const auto bad_prefix = run_cotrack({"security", "init", (d.path() / "other").string(), "--robot-prefix", "9x"});
  EXPECT_EQ(bad_prefix.status, 2);
  EXPECT_NE(bad_prefix.err.find("--robot-prefix"), std::string::npos) << bad_prefix.err;
  const auto not_a_keystore = run_cotrack({"security", "check", d.path().string()});
  EXPECT_EQ(not_a_keystore.status, 2);
  const auto no_such = run_cotrack({"security", "revoke", k.string(), "/cotrack/robot9"});
  EXPECT_EQ(no_such.status, 2);
  EXPECT_NE(no_such.err.find("/cotrack/robot9"), std::string::npos) << no_such.err;
  EXPECT_EQ(siblings(), 0u) << "a temporary folder was left beside the keystore";
  EXPECT_EQ(std::count(again.err.begin(), again.err.end(), '\n'), 1) << again.err;
}

TEST(SecurityKeystore, CheckFindsATamperedPermissionsFile) {
  Scratch d;
  const fs::path k = make_keystore(d.path());
  const fs::path p7s = k / "enclaves/cotrack/robot2/permissions.p7s";
  std::string text = slurp(p7s);
  const std::size_t at = text.find("rt/robot2/cmd_vel");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "rt/robot3/cmd_vel");  // robot 2 grants itself robot 3's commands
  std::ofstream(p7s, std::ios::trunc) << text;
  const auto check = run_cotrack({"security", "check", k.string()});
  EXPECT_EQ(check.status, 1) << check.out;
  EXPECT_NE(check.out.find("problem: permissions.p7s"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("1 enclave(s) FAILED"), std::string::npos) << check.out;
}

TEST(SecurityKeystore, AddRobotKeepsKeysAndRevokeVoidsTheRevokedFiles) {
  Scratch d;
  const fs::path k = make_keystore(d.path());
  const std::string robot1_key = slurp(k / "enclaves/cotrack/robot1/key.pem");
  const std::string robot4_permissions = slurp(k / "enclaves/cotrack/robot4/permissions.xml");
  const std::string chain = std::string(COTRACK_SOURCE_DIR) + "/scenarios/chain20.yaml";
  const auto add = run_cotrack({"security", "add-robot", k.string(), chain}, 120);
  ASSERT_EQ(add.status, 0) << add.out << add.err;
  EXPECT_NE(add.out.find("created /cotrack/robot5"), std::string::npos) << add.out;
  EXPECT_TRUE(fs::is_regular_file(k / "enclaves/cotrack/robot20/cert.pem"));
  EXPECT_EQ(slurp(k / "enclaves/cotrack/robot1/key.pem"), robot1_key);
  EXPECT_NE(slurp(k / "enclaves/cotrack/plant/permissions.xml").find("rt/robot20/cmd_vel"), std::string::npos);
  (void)robot4_permissions;
  const auto again = run_cotrack({"security", "add-robot", k.string(), chain}, 120);
  EXPECT_EQ(again.status, 0);
  EXPECT_NE(again.out.find("nothing to change"), std::string::npos) << again.out;

  // Revoke robot 3: its old files verify against the old CAs, not the new ones.
  const fs::path old = d.path() / "robot3-stolen";
  fs::copy(k / "enclaves/cotrack/robot3", old);
  const auto revoke = run_cotrack({"security", "revoke", k.string(), "/cotrack/robot3"}, 120);
  ASSERT_EQ(revoke.status, 0) << revoke.out << revoke.err;
  EXPECT_FALSE(fs::exists(k / "enclaves/cotrack/robot3"));
  const std::string id_ca = (k / "public/identity_ca.cert.pem").string(),
                    perm_ca = (k / "public/permissions_ca.cert.pem").string();
  EXPECT_TRUE(verifies({"verify", "-CAfile", (old / "identity_ca.cert.pem").string(), (old / "cert.pem").string()}));
  EXPECT_FALSE(verifies({"verify", "-CAfile", id_ca, (old / "cert.pem").string()}));
  EXPECT_FALSE(verifies({"smime", "-verify", "-in", (old / "permissions.p7s").string(), "-CAfile", perm_ca, "-out",
                         "/dev/null"}));
  EXPECT_EQ(slurp(k / "enclaves/cotrack/robot1/key.pem"), robot1_key);
  EXPECT_TRUE(verifies({"verify", "-CAfile", id_ca, (k / "enclaves/cotrack/robot1/cert.pem").string()}));
  const auto check = run_cotrack({"security", "check", k.string()}, 120);
  EXPECT_EQ(check.status, 0) << check.out;
}

TEST(SecuredProcesses, EnforceWithAMissingOrWrongKeystoreExitsTwoNamingTheFile) {
  LoopbackDomain domain;
  Scratch d;
  const fs::path k = make_keystore(d.path());
  const Env enable("ROS_SECURITY_ENABLE", "true"), enforce("ROS_SECURITY_STRATEGY", "Enforce");
  const std::vector<std::string> plant{"plant", kPaperYaml, "--domain", domain.arg(), "--duration", "0.5"};
  {
    const Env none("ROS_SECURITY_KEYSTORE", nullptr);
    const auto r = run_cotrack(plant);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find("ROS_SECURITY_KEYSTORE"), std::string::npos) << r.err;
  }
  const Env keystore("ROS_SECURITY_KEYSTORE", k.c_str());
  {
    auto args = plant;
    args.insert(args.end(), {"--enclave", "/cotrack/nobody"});
    const auto r = run_cotrack(args);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find((k / "enclaves/cotrack/nobody").string()), std::string::npos) << r.err;
  }
  {
    // cotrack monitor too, its enclave given as ROS 2 spells it; by default /cotrack/monitor.
    const std::vector<std::string> monitor{"monitor", kPaperYaml, "--domain", domain.arg(), "--wait", "1"};
    auto args = monitor;
    args.insert(args.end(), {"--ros-args", "--enclave", "/cotrack/nobody"});
    const auto r = run_cotrack(args);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find((k / "enclaves/cotrack/nobody").string()), std::string::npos) << r.err;
    const auto own = run_cotrack(monitor);
    EXPECT_EQ(own.status, 1) << own.out << own.err;  // secured, and no fleet on the domain
    EXPECT_NE(own.out.find("secured as /cotrack/monitor"), std::string::npos) << own.out << own.err;
  }
  {
    fs::remove(k / "enclaves/cotrack/plant/permissions.p7s");
    const auto r = run_cotrack(plant);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find((k / "enclaves/cotrack/plant/permissions.p7s").string()), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  {
    // A wrong keystore: the plant's permissions signed by another keystore's permissions CA.
    Scratch other;
    const fs::path k2 = make_keystore(other.path());
    fs::copy_file(k2 / "enclaves/cotrack/plant/permissions.p7s", k / "enclaves/cotrack/plant/permissions.p7s");
    const auto r = run_cotrack(plant);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find((k / "enclaves/cotrack/plant").string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("DDS Security refused enclave /cotrack/plant"), std::string::npos) << r.err;
  }
  {
    // ROS_SECURITY_ENCLAVE_OVERRIDE wins over --enclave, as in ROS 2: the files are the
    // override's (here missing), the process's own enclave name is not looked up.
    const Env override_enclave("ROS_SECURITY_ENCLAVE_OVERRIDE", "/cotrack/elsewhere");
    const auto r = run_cotrack(plant);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find((k / "enclaves/cotrack/elsewhere").string()), std::string::npos) << r.err;
    const Env bad("ROS_SECURITY_ENCLAVE_OVERRIDE", "not/an/enclave");
    const auto b = run_cotrack(plant);
    EXPECT_EQ(b.status, 2);
    EXPECT_NE(b.err.find("ROS_SECURITY_ENCLAVE_OVERRIDE"), std::string::npos) << b.err;
  }
  {
    const Env override_enclave("ROS_SECURITY_ENCLAVE_OVERRIDE", "/cotrack/monitor");
    auto args = plant;
    args.insert(args.end(), {"--enclave", "/cotrack/nobody"});
    const auto r = run_cotrack(args);
    // The monitor's files, not /cotrack/nobody's: secured, and refused the plant's odometry.
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find((k / "enclaves/cotrack/monitor/permissions.p7s").string() +
                         ": enclave /cotrack/nobody may not publish rt/tf (Not Allowed By Security)"),
              std::string::npos)
        << r.err;
  }
  {
    // Permissive: a missing enclave runs unsecured, and says so.
    const Env permissive("ROS_SECURITY_STRATEGY", "Permissive");
    auto args = plant;
    args.insert(args.end(), {"--enclave", "/cotrack/nobody"});
    const auto r = run_cotrack(args);
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_NE(r.err.find("running unsecured"), std::string::npos) << r.err;
  }
}

TEST(SecuredProcesses, RobotTwoMayNotWriteRobotThreesTopics) {
  LoopbackDomain domain;
  Scratch d;
  const fs::path k = make_keystore(d.path());
  const rt::Participant robot2(domain.id(), rt::RosDistro::jazzy, enclave_security(k, "/cotrack/robot2"));
  EXPECT_TRUE(robot2.secured());
  EXPECT_NO_THROW(rt::Writer<rt::wire::Twist>(robot2, "rt/robot2/cmd_vel", rt::QosProfile::publish_default()));
  EXPECT_NO_THROW(rt::Writer<rt::wire::Broadcast>(robot2, "rt/robot2/cotrack/broadcast", rt::QosProfile::broadcast()));
  for (const char* topic : {"rt/robot3/cmd_vel", "rt/robot1/cmd_vel"}) {
    try {
      rt::Writer<rt::wire::Twist> w(robot2, topic, rt::QosProfile::publish_default());
      ADD_FAILURE() << "robot 2 created a writer on " << topic;
    } catch (const cotrack::InputError& e) {
      // Cyclone's DDS_RETCODE_NOT_ALLOWED_BY_SECURITY, named as the user's configuration.
      // (Refused at the topic already: it is in none of robot 2's rules.)
      EXPECT_NE(std::string(e.what()).find("enclave /cotrack/robot2 may not publish or subscribe " + std::string(topic) +
                                           " (Not Allowed By Security)"),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find((k / "enclaves/cotrack/robot2/permissions.p7s").string()), std::string::npos);
    }
  }
  EXPECT_THROW(rt::Writer<rt::wire::Broadcast>(robot2, "rt/robot3/cotrack/broadcast", rt::QosProfile::broadcast()),
               cotrack::InputError);
  EXPECT_THROW(rt::Writer<rt::wire::Broadcast>(robot2, "rt/leader/cotrack/broadcast", rt::QosProfile::broadcast()),
               cotrack::InputError);
  // It reads its in-neighbour's broadcast (robot 1's), not robot 3's.
  EXPECT_NO_THROW(rt::Reader<rt::wire::Broadcast>(robot2, "rt/robot1/cotrack/broadcast", rt::QosProfile::broadcast()));
  EXPECT_THROW(rt::Reader<rt::wire::Broadcast>(robot2, "rt/robot3/cotrack/broadcast", rt::QosProfile::broadcast()),
               cotrack::InputError);
}

TEST(SecuredProcesses, ASecuredPlantNeverHearsAnUnauthenticatedWriter) {
  LoopbackDomain domain;
  Scratch d;
  const fs::path k = make_keystore(d.path());
  std::optional<ChildProcess> plant;
  {
    const Env enable("ROS_SECURITY_ENABLE", "true"), enforce("ROS_SECURITY_STRATEGY", "Enforce"),
        keystore("ROS_SECURITY_KEYSTORE", k.c_str());
    plant.emplace(std::vector<std::string>{COTRACK_CLI, "plant", kPaperYaml, "--domain", domain.arg()}, d.path() / "plant.log");
  }
  // This process is robot 3's node (its enclave): it reads robot 3's odometry and may write
  // its cmd_vel. (Cyclone gives a process one identity per domain, see below; the attacker is
  // a program of its own: tests/runtime/ros_peer, no cotrack code, no credentials.)
  const rt::Participant robot3(domain.id(), rt::RosDistro::jazzy, enclave_security(k, "/cotrack/robot3"));
  rt::Reader<rt::wire::Odometry> odom(robot3, "rt/robot3/odom", rt::QosProfile::subscribe_best_effort(100));

  using Clock = std::chrono::steady_clock;
  auto yaws_for = [&](std::chrono::milliseconds span, rt::Writer<rt::wire::Twist>* writer) {
    std::vector<double> yaws;
    const auto end = Clock::now() + span;
    while (Clock::now() < end) {
      if (writer) writer->write(spin());
      for (const auto& m : odom.take())
        if (const auto p = rt::planar_of(m.message)) yaws.push_back(p->yaw);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return yaws;
  };
  // The plant is up once the secured observer hears it (bounded: 20 s).
  const auto up_by = Clock::now() + std::chrono::seconds(20);
  while (odom.matched_writers() == 0 && Clock::now() < up_by && plant->running())
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(odom.matched_writers(), 0u) << plant->log();

  // The attack of issue 22: v = 0, ω = 3 on rt/robot3/cmd_vel (every 10 ms for 3 s).
  ChildProcess attacker({COTRACK_ROS_PEER_NOTYPEINFO, "pub", domain.arg(), "rt/robot3/cmd_vel", "0", "3", "3"},
                        d.path() / "attacker.log");
  const std::vector<double> attacked = yaws_for(std::chrono::milliseconds(3500), nullptr);
  EXPECT_EQ(attacker.wait_exit(std::chrono::seconds(10)).value_or(-1), 0) << attacker.log();
  ASSERT_GT(attacked.size(), 100u);
  for (const double y : attacked) EXPECT_NEAR(y, attacked.front(), 1e-12);  // robot 3 never turned

  // Robot 3's own node may drive it: the same commands from its enclave turn it, and an
  // unauthenticated reader of them hears nothing.
  rt::Writer<rt::wire::Twist> own(robot3, "rt/robot3/cmd_vel", rt::QosProfile::publish_default());
  const auto matched_by = Clock::now() + std::chrono::seconds(20);
  while (own.matched_readers() == 0 && Clock::now() < matched_by) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(own.matched_readers(), 0u);
  ChildProcess eavesdropper({COTRACK_ROS_PEER_NOTYPEINFO, "sub", domain.arg(), "rt/robot3/cmd_vel", "1", "2"},
                            d.path() / "eavesdropper.log");
  const std::vector<double> driven = yaws_for(std::chrono::milliseconds(1500), &own);
  ASSERT_FALSE(driven.empty());
  EXPECT_GT(std::abs(std::remainder(driven.back() - attacked.front(), 2 * M_PI)), 0.5);
  EXPECT_EQ(own.matched_readers(), 1u);  // the plant only
  EXPECT_EQ(eavesdropper.wait_exit(std::chrono::seconds(10)).value_or(-1), 3) << eavesdropper.log();  // timed out
  EXPECT_EQ(plant->stop(), 0) << plant->log();
}

/// A lockstep launch (deterministic): its summary.json.
nlohmann::json lockstep_launch(const fs::path& out, const LoopbackDomain& domain) {
  const auto r = run_child({"/usr/bin/nice", "-n", "19", COTRACK_CLI, "launch", kPaperYaml, "--out", out.string(), "--domain",
                            domain.arg(), "--sim-time", "--duration", "5", "--rate", "25", "--real-time-factor", "0"},
                           {.timeout_s = 120});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  std::ifstream in(out / "summary.json");
  return nlohmann::json::parse(in, nullptr, false);
}

TEST(Secured, FleetInLockstepEqualsTheUnsecuredOneEncryptedOrSigned) {
  LoopbackDomain domain;
  Scratch d;
  const fs::path encrypted = make_keystore(d.path() / "e"), signed_only = make_keystore(d.path() / "s", {"--sign-only"});
  const nlohmann::json open = lockstep_launch(d.path() / "open", domain);
  ASSERT_FALSE(open.is_discarded());
  for (const fs::path& k : {encrypted, signed_only}) {
    SCOPED_TRACE(k.string());
    const fs::path out = k.parent_path() / "run";
    nlohmann::json secured;
    {
      const Env enable("ROS_SECURITY_ENABLE", "true"), enforce("ROS_SECURITY_STRATEGY", "Enforce"),
          keystore("ROS_SECURITY_KEYSTORE", k.c_str());
      secured = lockstep_launch(out, domain);
    }
    ASSERT_FALSE(secured.is_discarded());
    EXPECT_NEAR(open["launch"]["deviation_from_simulation_m"].get<double>(),
                secured["launch"]["deviation_from_simulation_m"].get<double>(), 1e-9);
    EXPECT_NEAR(open["final_max_error"].get<double>(), secured["final_max_error"].get<double>(), 1e-9);
    EXPECT_EQ(slurp(d.path() / "open" / "trajectory.csv"), slurp(out / "trajectory.csv"));
    // Secured, every process still finds the others' writers in ros_discovery_info: no foreign
    // writer, no implausible broadcast (runtime/foreign_writers.hpp).
    EXPECT_EQ(secured["launch"]["messages"]["foreign_writers"].get<std::uint64_t>(), 0u);
    EXPECT_EQ(secured["launch"]["messages"]["refused_implausible"].get<std::uint64_t>(), 0u);
    // Each process ran secured under its own enclave.
    EXPECT_NE(slurp(out / "logs" / "plant.log").find("secured as /cotrack/plant"), std::string::npos);
    EXPECT_NE(slurp(out / "logs" / "node-3.log").find("secured as /cotrack/robot3"), std::string::npos);
    EXPECT_NE(slurp(out / "logs" / "leader.log").find("secured as /cotrack/leader"), std::string::npos);
  }
}

TEST(SecuredProcesses, CycloneGivesAProcessOneIdentityPerDomain) {
  // Cyclone 0.10.2: a second secured participant of another enclave in the same process and
  // domain is held to the first one's permissions (robot 3's own cmd_vel refused below), and an
  // unsecured one is refused outright. So a cotrack process has one enclave, and `cotrack
  // launch` runs its --mcap recorder under its own (docs/security.md).
  LoopbackDomain domain;
  Scratch d;
  const fs::path k = make_keystore(d.path());
  const rt::Participant monitor(domain.id(), rt::RosDistro::jazzy, enclave_security(k, "/cotrack/monitor"));
  const rt::Participant robot3(domain.id(), rt::RosDistro::jazzy, enclave_security(k, "/cotrack/robot3"));
  EXPECT_THROW(rt::Writer<rt::wire::Twist>(robot3, "rt/robot3/cmd_vel", rt::QosProfile::publish_default()),
               cotrack::InputError);
  EXPECT_NO_THROW(rt::Reader<rt::wire::Twist>(robot3, "rt/robot3/cmd_vel", rt::QosProfile::subscribe_best_effort()));
  EXPECT_THROW(rt::Participant(domain.id()), cotrack::InputError);
}

namespace {

/// The positions of every node at the last output time of a run folder's trajectory.csv.
std::map<int, std::pair<double, double>> last_positions(const fs::path& dir) {
  std::map<int, std::pair<double, double>> out;
  double last = -1;
  for (const std::string& row : cotrack::testing::lines_of(slurp(dir / "trajectory.csv"))) {
    double t, x, y;
    int node;
    if (std::sscanf(row.c_str(), "%lf,%d,%lf,%lf", &t, &node, &x, &y) != 4) continue;
    if (t > last + 1e-9) out.clear(), last = t;
    out[node] = {x, y};
  }
  return out;
}

}  // namespace

// In real time, as tests/launch's RealTimeFleetOfFour…: the secured fleet stays ten times closer
// to the paper's loop than a loop latching data one sample old (the gather's claim,
// docs/runtime.md). Real time on a shared machine: this runs two processes' worth of wall time.
TEST(Secured, RealTimeFleetOfFourStaysWithinTheLaunchTestsBound) {
  LoopbackDomain domain;
  Scratch d;
  const fs::path k = make_keystore(d.path());
  for (const auto& [name, sets] : std::vector<std::pair<std::string, std::string>>{{"ideal", ""}, {"stale", "network.delay=0.04"}}) {
    std::vector<std::string> args{"run", kPaperYaml, "--set", "simulation.t_final=5", "--out", (d.path() / name).string()};
    if (!sets.empty()) args.insert(args.end(), {"--set", sets});
    ASSERT_EQ(run_cotrack(args).status, 0);
  }
  const auto ideal = last_positions(d.path() / "ideal"), stale = last_positions(d.path() / "stale");
  double one_sample_old = 0;
  for (const auto& [node, p] : ideal)
    one_sample_old = std::max(one_sample_old, std::hypot(p.first - stale.at(node).first, p.second - stale.at(node).second));
  ASSERT_GT(one_sample_old, 0.01);
  cotrack::testing::ChildResult r;
  {
    const Env enable("ROS_SECURITY_ENABLE", "true"), enforce("ROS_SECURITY_STRATEGY", "Enforce"),
        keystore("ROS_SECURITY_KEYSTORE", k.c_str());
    r = run_cotrack({"launch", kPaperYaml, "--out", (d.path() / "secured").string(), "--domain", domain.arg(), "--duration", "5"}, 120);
  }
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  std::ifstream in(d.path() / "secured" / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  ASSERT_FALSE(summary.is_discarded());
  const double deviation = summary["launch"]["deviation_from_simulation_m"].get<double>();
  EXPECT_LT(deviation, one_sample_old / 10) << deviation << " vs " << one_sample_old << "\n" << r.out;
  EXPECT_GE(summary["launch"]["outputs"].get<int>(), 120);
  EXPECT_NE(slurp(d.path() / "secured" / "logs" / "node-1.log").find("secured as /cotrack/robot1"), std::string::npos);
}
