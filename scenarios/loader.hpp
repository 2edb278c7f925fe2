#pragma once
// Loading scenario and suite files (yaml-cpp). Every error is a ScenarioError whose message starts
// with "file:line:" and names the key, the value and what is allowed; unknown keys are errors.
#include <stdexcept>
#include <string>

#include "scenarios/spec.hpp"

namespace storm::scenarios {

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Throws ScenarioError naming file, line, key and what is allowed.
[[noreturn]] void fail(const Origin& at, const std::string& message);

ScenarioSpec load_scenario(const std::string& path);
ScenarioSpec parse_scenario(const std::string& yaml_text, const std::string& file_name);
SuiteSpec load_suite(const std::string& path);
SuiteSpec parse_suite(const std::string& yaml_text, const std::string& file_name);

/// True when the file's top level has `jobs` (a suite) rather than `name` + scenario keys.
bool is_suite_file(const std::string& path);

}  // namespace storm::scenarios
