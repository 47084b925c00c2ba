// The dpn tool's subcommands. Each lives in its own src/tools/cmd_<name>.cpp and registers itself with
// DPN_COMMAND, so adding one touches no other file.
#pragma once

#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "args.hpp"

namespace depth_polygon_nav::tools {

struct Command {
  std::string name;
  std::string summary;  ///< one line for `dpn --help`
  std::string usage;    ///< full text for `dpn NAME --help`
  std::function<int(const Args&)> run;
  std::set<std::string> flags;  ///< options that take no value
};

std::map<std::string, Command>& commandRegistry();

struct CommandRegistrar {
  explicit CommandRegistrar(Command c) {
    auto& r = commandRegistry();
    r[c.name] = std::move(c);
  }
};

}  // namespace depth_polygon_nav::tools

#define DPN_COMMAND_CAT2(a, b) a##b
#define DPN_COMMAND_CAT(a, b) DPN_COMMAND_CAT2(a, b)
/// DPN_COMMAND("project", "one-line summary", "usage text", runProject);
#define DPN_COMMAND(name, summary, usage, fn) DPN_COMMAND_WITH_FLAGS(name, summary, usage, fn, {})
/// The same for a command with value-less options: DPN_COMMAND_WITH_FLAGS(..., fn, {"fra", "verbose"}).
#define DPN_COMMAND_WITH_FLAGS(name, summary, usage, fn, flags)              \
  static const ::depth_polygon_nav::tools::CommandRegistrar DPN_COMMAND_CAT( \
      dpn_cmd_, __LINE__)(::depth_polygon_nav::tools::Command{name, summary, usage, fn, std::set<std::string> flags})
