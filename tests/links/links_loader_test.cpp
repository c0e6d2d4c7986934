// The scenario keys of issue 14: `links:` and the failsafe / age-rule parameters, with bad
// values rejected naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/scenario.hpp"
#include "common/scenario_params.hpp"
#include "common/scenario_yaml.hpp"

namespace swarm {
namespace {

const std::string kBase = R"(name: t
uavs: [{id: 1, x: 0, y: 0, z: 20}]
targets: [{id: 1, x: 0, y: 0}]
)";

/// The ScenarioError of `text`, or a failure.
ScenarioError error_of(const std::string& text, const std::vector<ParamOverride>& o = {}) {
  try {
    parse_scenario(text, "t.yaml", o);
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return ScenarioError("", 0, "", "");
}

TEST(LinksLoader, DefaultsAndFullSection) {
  const Scenario none = parse_scenario(kBase, "t.yaml");
  EXPECT_FALSE(none.links.has_value());
  EXPECT_EQ(none.params.failsafe_timeout, 0.5);
  EXPECT_EQ(none.params.row_age_limit, 0.1);

  const Scenario empty = parse_scenario(kBase + "links:\n", "t.yaml");
  ASSERT_TRUE(empty.links.has_value());
  EXPECT_EQ(empty.links->loss, 0.0);
  EXPECT_EQ(empty.links->delay_ticks, 0);
  EXPECT_TRUE(std::isinf(empty.links->range_m));

  const Scenario full = parse_scenario(
      kBase + "links: {loss: 0.25, delay_ticks: 3, range_m: 150, seed: 99}\n", "t.yaml");
  ASSERT_TRUE(full.links.has_value());
  EXPECT_EQ(full.links->loss, 0.25);
  EXPECT_EQ(full.links->delay_ticks, 3);
  EXPECT_EQ(full.links->range_m, 150.0);
  EXPECT_EQ(full.links->seed, 99u);
}

TEST(LinksLoader, BadValuesNameTheKey) {
  struct Case {
    std::string links;
    std::string key;
    std::string message;
  };
  for (const Case& c : {
           Case{"{loss: 1}", "links.loss", "must lie in [0, 1), got 1"},
           Case{"{loss: -0.1}", "links.loss", "must lie in [0, 1)"},
           Case{"{range_m: 0}", "links.range_m", "must be > 0 m"},
           Case{"{delay_ticks: -1}", "links.delay_ticks", "must be >= 0 ticks"},
           Case{"{delay_ticks: 1.5}", "links.delay_ticks", "expected an integer"},
           Case{"{delay_ticks: 11}", "links.delay_ticks", "exceeds the age limit of 10 ticks"},
           Case{"{seed: -3}", "links.seed", "must be >= 0"},
           Case{"{los: 0.1}", "links.los", "unknown key 'los' (did you mean 'loss'?)"},
           Case{"[0.1]", "links", "expected a mapping"},
       }) {
    SCOPED_TRACE(c.links);
    const ScenarioError e = error_of(kBase + "links: " + c.links + "\n");
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
  }
}

TEST(LinksLoader, FailsafeAndAgeParametersAreTableRowsWithTheirChecks) {
  const Scenario s = parse_scenario(
      "params: {failsafe: {timeout: 0.25, k_v: 1, k_omega: 3, k_z: 4, d_z: 4}, "
      "row_age_limit: 0.3}\n" + kBase,
      "t.yaml");
  EXPECT_EQ(s.params.failsafe_timeout, 0.25);
  EXPECT_EQ(s.params.failsafe_kv, 1.0);
  EXPECT_EQ(s.params.failsafe_komega, 3.0);
  EXPECT_EQ(s.params.failsafe_kz, 4.0);
  EXPECT_EQ(s.params.failsafe_dz, 4.0);
  EXPECT_EQ(s.params.row_age_limit, 0.3);
  for (const char* key : {"failsafe.timeout", "failsafe.k_v", "failsafe.k_omega",
                          "failsafe.k_z", "failsafe.d_z", "row_age_limit"}) {
    EXPECT_NE(find_param(key), nullptr) << key;
  }
  EXPECT_EQ(error_of(kBase, {{"failsafe.timeout", "0"}}).key(), "params.failsafe.timeout");
  EXPECT_EQ(error_of(kBase, {{"failsafe.k_z", "-1"}}).key(), "params.failsafe.k_z");
  EXPECT_EQ(error_of(kBase, {{"row_age_limit", "-0.1"}}).key(), "params.row_age_limit");
  EXPECT_EQ(error_of("params: {failsafe: {timeot: 1}}\n" + kBase).key(),
            "params.failsafe.timeot");
  // A longer age limit admits a longer delay.
  EXPECT_NO_THROW(parse_scenario(kBase + "links: {delay_ticks: 30}\n", "t.yaml",
                                 {{"row_age_limit", "0.3"}}));
}

TEST(LinksLoader, YamlWriterRoundTripsTheLinks) {
  for (const std::string links : {"", "links:\n", "links: {loss: 0.1, delay_ticks: 2, seed: 5}\n",
                                  "links: {range_m: 123.5}\n"}) {
    SCOPED_TRACE(links);
    const Scenario a = parse_scenario(kBase + links, "t.yaml");
    const Scenario b = parse_scenario(scenario_to_yaml(a), "t.yaml");
    ASSERT_EQ(a.links.has_value(), b.links.has_value());
    if (!a.links) continue;
    EXPECT_EQ(a.links->loss, b.links->loss);
    EXPECT_EQ(a.links->delay_ticks, b.links->delay_ticks);
    EXPECT_EQ(a.links->range_m, b.links->range_m);
    EXPECT_EQ(a.links->seed, b.links->seed);
  }
}

}  // namespace
}  // namespace swarm
