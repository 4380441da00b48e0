// `cotrack security`: DDS Security keystores for a fleet, in SROS2's layout
// (runtime/security/keystore.hpp), with least-privilege permissions from the scenario's graph
// (runtime/security/policy.hpp). docs/security.md.

#include <fmt/format.h>

#include <string>
#include <vector>

#include "commands.hpp"
#include "cotrack/error.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/security/keystore.hpp"
#include "cotrack/runtime/security/policy.hpp"

namespace cotrack::cli {
namespace {

namespace sec = runtime::security;

struct SecurityArgs {
  std::string keystore;
  ScenarioArgs scenario;
  std::string robot_prefix = "robot";
  int nodes_per_process = 1;
  bool sign_only = false;
  int days = 3650;
  std::vector<std::string> enclaves;  // revoke
};

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

void print_change(const std::string& keystore, const sec::KeystoreChange& c) {
  if (!c.created.empty()) fmt::print("cotrack security: {}: created {}\n", keystore, joined(c.created));
  if (!c.removed.empty()) fmt::print("cotrack security: {}: revoked {}\n", keystore, joined(c.removed));
  if (!c.updated.empty()) fmt::print("cotrack security: {}: re-signed {}\n", keystore, joined(c.updated));
  if (c.created.empty() && c.updated.empty() && c.removed.empty())
    fmt::print("cotrack security: {}: nothing to change ({} enclaves as they were)\n", keystore, c.unchanged.size());
}

std::vector<sec::Grant> grants_of(const SecurityArgs& a) {
  const Scenario s = load_scenario(a.scenario);
  (void)runtime::TopicNames(a.robot_prefix);  // InputError (--robot-prefix) first
  return sec::fleet_grants(s, {a.robot_prefix, a.nodes_per_process});
}

sec::KeystoreOptions keystore_options(const SecurityArgs& a) {
  if (a.days < 1) throw InputError({"--days", 0, ""}, "expected a positive number of days");
  return {a.sign_only, a.days};
}

int init(const SecurityArgs& a) {
  const sec::KeystoreOptions o = keystore_options(a);
  const std::vector<sec::Grant> grants = grants_of(a);
  print_change(a.keystore, sec::init_keystore(a.keystore, grants, o));
  fmt::print("cotrack security: {}: governance {}; give each process its enclave folder (enclaves/…) and keep "
             "private/ off the robots; then ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE={} "
             "ROS_SECURITY_STRATEGY=Enforce\n",
             a.keystore, a.sign_only ? "signs (--sign-only)" : "encrypts", a.keystore);
  return 0;
}

int add_robot(const SecurityArgs& a) {
  const sec::KeystoreOptions o = keystore_options(a);
  print_change(a.keystore, sec::update_keystore(a.keystore, grants_of(a), o));
  return 0;
}

int revoke(const SecurityArgs& a) {
  const sec::KeystoreChange c = sec::revoke_enclaves(a.keystore, a.enclaves, keystore_options(a));
  print_change(a.keystore, c);
  fmt::print("cotrack security: {}: new identity and permissions CAs: install every enclave's folder again; "
             "files made before no longer authenticate against them\n",
             a.keystore);
  return 0;
}

int check(const SecurityArgs& a) {
  const sec::KeystoreCheck c = sec::check_keystore(a.keystore);
  fmt::print("{}", sec::check_table(c));
  for (const std::string& p : c.problems) fmt::print("problem: {}\n", p);
  std::size_t bad = 0;
  for (const auto& e : c.enclaves) bad += e.problems.empty() ? 0 : 1;
  fmt::print("cotrack security: {}: {} enclaves, governance {}, {}\n", a.keystore, c.enclaves.size(), c.protection,
             c.ok() ? "every signature and certificate verified" : fmt::format("{} enclave(s) FAILED", bad + c.problems.size()));
  return c.ok() ? 0 : 1;
}

void add_fleet_options(CLI::App* cmd, SecurityArgs& a) {
  cmd->add_option("--robot-prefix", a.robot_prefix, "Robot I is named <prefix>I (default robot), its enclave /cotrack/<prefix>I")
      ->type_name("NAME");
  cmd->add_option("--nodes-per-process", a.nodes_per_process,
                  "Also the enclaves of `cotrack launch --nodes-per-process M`'s hosts, /cotrack/<prefix>A_to_B:\n"
                  "the union of their robots' permissions (one participant, one identity)")
      ->type_name("M");
  cmd->add_option("--days", a.days, "Validity of the certificates and permissions (default 3650)")->type_name("D");
}

}  // namespace

Action add_security_command(CLI::App& app) {
  auto args = std::make_shared<SecurityArgs>();
  CLI::App* cmd = app.add_subcommand(
      "security",
      "DDS Security keystores in ROS 2's SROS2 layout: an identity CA, a permissions CA, and an enclave\n"
      "per process with least-privilege permissions from the scenario's graph (docs/security.md).\n\n"
      "Examples:\n"
      "  cotrack security init keys scenarios/paper.yaml\n"
      "  cotrack security check keys\n"
      "  cotrack security add-robot keys scenarios/paper-5.yaml   # a robot or an edge more\n"
      "  cotrack security revoke keys /cotrack/robot3               # new CAs, robot 3's files void\n"
      "  ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE=keys ROS_SECURITY_STRATEGY=Enforce \\\n"
      "      cotrack launch scenarios/paper.yaml --out out/secured");
  cmd->require_subcommand(1);

  CLI::App* init_cmd = cmd->add_subcommand(
      "init", "Create KEYSTORE (a new or empty folder) for SCENARIO's fleet: CAs, governance, every enclave");
  init_cmd->add_option("KEYSTORE", args->keystore, "The keystore folder to create")->required();
  add_scenario_options(init_cmd, args->scenario, {" for the robots and the graph", "", false});
  add_fleet_options(init_cmd, *args);
  init_cmd->add_flag("--sign-only", args->sign_only,
                     "Governance signs discovery, liveliness and topic data instead of encrypting them");

  CLI::App* add_cmd = cmd->add_subcommand(
      "add-robot",
      "Bring KEYSTORE to SCENARIO's fleet and graph: new robots get an enclave, every enclave whose\n"
      "permissions change (new edges into it, the plant's new robots) gets them re-signed");
  add_cmd->add_option("KEYSTORE", args->keystore, "The keystore")->required();
  add_scenario_options(add_cmd, args->scenario, {" with the robot(s) added or the graph changed", "", true});
  add_fleet_options(add_cmd, *args);

  CLI::App* revoke_cmd = cmd->add_subcommand(
      "revoke",
      "Remove ENCLAVE(s) and make new CAs: every other enclave is re-issued (its key kept) and re-signed,\n"
      "so the revoked certificate and permissions authenticate nowhere the new files are installed");
  revoke_cmd->add_option("KEYSTORE", args->keystore, "The keystore")->required();
  revoke_cmd->add_option("ENCLAVE", args->enclaves, "Enclave(s) to revoke, e.g. /cotrack/robot3")->required();
  revoke_cmd->add_option("--days", args->days, "Validity of the new certificates (default 3650)")->type_name("D");

  CLI::App* rotate_cmd = cmd->add_subcommand(
      "rotate", "New CAs for KEYSTORE: every enclave re-issued (its key kept) and re-signed (revoke, dropping none)");
  rotate_cmd->add_option("KEYSTORE", args->keystore, "The keystore")->required();
  rotate_cmd->add_option("--days", args->days, "Validity of the new certificates (default 3650)")->type_name("D");

  CLI::App* check_cmd = cmd->add_subcommand(
      "check",
      "Verify KEYSTORE (certificates against the identity CA, governance and permissions against the\n"
      "permissions CA) and print what each enclave may publish and subscribe. Exit 1 if anything fails");
  check_cmd->add_option("KEYSTORE", args->keystore, "The keystore")->required();

  cmd->footer("Exit status: 0 ok, 1 check found a problem, 2 bad input (nothing is changed then).");
  return [args, init_cmd, add_cmd, revoke_cmd, rotate_cmd, check_cmd] {
    if (init_cmd->parsed()) return init(*args);
    if (add_cmd->parsed()) return add_robot(*args);
    if (revoke_cmd->parsed() || rotate_cmd->parsed()) return revoke(*args);
    if (check_cmd->parsed()) return check(*args);
    return 2;
  };
}

}  // namespace cotrack::cli
