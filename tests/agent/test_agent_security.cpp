// DDS Security per robot with a real agent: identities made by scripts/dds-certs.sh, a
// console granted one robot drives it and is named by its certificate, a console granted
// another robot cannot even open this robot's command streams.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "agent_test_util.hpp"
#include "clickgo/service/agent_service.hpp"
#include "clickgo/service/console_client.hpp"
#include "clickgo/transport/node.hpp"

namespace clickgo::service {
namespace {

class AgentSecurity : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("command -v openssl > /dev/null 2>&1") != 0) {
      GTEST_SKIP() << "openssl not installed: cannot make test certificates";
    }
    robot_ = test::privateRobotId() + "s";
    dir_ = std::filesystem::temp_directory_path() /
           ("clickgo_agent_certs_" + std::to_string(::getpid()));
    const std::string cmd = std::string(CLICKGO_SOURCE_DIR) + "/scripts/dds-certs.sh " +
                            dir_.string() + " agent:" + robot_ + " console:op1=" + robot_ +
                            " console:op2=webot_2 > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ConsoleClientOptions consoleOptions(const std::string& identity, const AgentOptions& o) {
    ConsoleClientOptions c;
    c.domain_id = o.domain_id;
    c.robot_id = robot_;
    c.client_id = identity + "@desk";
    c.loopback_only = true;
    c.lease_duration_s = 1.0;
    c.security_dir = (dir_ / identity).string();
    return c;
  }
  std::string robot_;
  std::filesystem::path dir_;
};

TEST_F(AgentSecurity, AGrantedConsoleDrivesAndIsNamedByItsCertificate) {
  AgentOptions o = test::agentOptions();
  o.robot_id = robot_;
  o.security_dir = (dir_ / robot_).string();
  o.log_json = true;
  std::stringstream log;
  AgentService agent(o, log);
  agent.start();
  ConsoleClient op1(consoleOptions("op1", o));
  ASSERT_TRUE(op1.waitForDescription(30.0, nullptr));
  ASSERT_GE(test::waitUntil([&] { return !agent.snapshot().controller_id.empty(); }, 15.0), 0.0)
      << log.str();
  const std::string name = agent.snapshot().controller_id;
  EXPECT_NE(name.find("CN=op1"), std::string::npos) << name;
  EXPECT_EQ(name.find("op1@desk"), std::string::npos) << "the certificate names it, not itself";
  op1.startJoystick(0.2, 0.0);
  EXPECT_GE(test::waitUntil([&] { return agent.snapshot().commanded_v_mps > 0.05; }, 5.0), 0.0);
  op1.stopJoystick();
  agent.stop();
}

TEST_F(AgentSecurity, AConsoleGrantedAnotherRobotCannotOpenThisRobotsCommands) {
  AgentOptions o = test::agentOptions();
  o.robot_id = robot_;
  EXPECT_THROW(ConsoleClient op2(consoleOptions("op2", o)), transport::TransportError);
}

}  // namespace
}  // namespace clickgo::service
