// dpn: offline access to every stage of depth_polygon_nav. `dpn --help` lists the subcommands.
#include <exception>
#include <iostream>

#include "command.hpp"

namespace depth_polygon_nav::tools {
std::map<std::string, Command>& commandRegistry() {
  static std::map<std::string, Command> registry;
  return registry;
}
}  // namespace depth_polygon_nav::tools

int main(int argc, char** argv) {
  using namespace depth_polygon_nav::tools;
  const auto& registry = commandRegistry();
  auto listCommands = [&](std::ostream& os) {
    os << "usage: dpn COMMAND [options]   (dpn COMMAND --help for its options)\n\ncommands:\n";
    for (const auto& [cmd, c] : registry) {
      os << "  " << cmd << std::string(cmd.size() < 20 ? 22 - cmd.size() : 2, ' ') << c.summary << "\n";
    }
  };
  if (argc < 2) {
    listCommands(std::cerr);
    return 2;
  }
  std::string name = argv[1];
  if (name == "-h" || name == "--help" || name == "help") {
    listCommands(std::cout);
    return 0;
  }
  auto it = registry.find(name);
  if (it == registry.end()) {
    std::cerr << "dpn: unknown command '" << name << "' (see dpn --help)\n";
    return 2;
  }
  std::vector<std::string> rest(argv + 2, argv + argc);
  try {
    std::set<std::string> flags = it->second.flags;
    flags.insert("help");
    Args args(rest, flags);
    if (args.help()) {
      std::cout << it->second.usage;
      return 0;
    }
    return it->second.run(args);
  } catch (const UsageError& e) {
    std::cerr << "dpn " << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dpn " << name << ": " << e.what() << "\n";
    return 1;
  }
}
