// angiofuse command line: one subcommand per clinical or engineering task (DESIGN.md lists
// them). Every subcommand prints one JSON object on stdout as its last output; errors go to
// stderr with a message naming the file and the problem, and a non-zero exit code.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "apps/angiofuse/commands.h"
#include "apps/cli/cli_values.h"

int main(int argc, char** argv) {
  CLI::App app{"angiofuse: fused 3DRA / CT-MR / fluoroscopy imaging for neuro-interventions"};
  app.require_subcommand(1);
  af::app::registerInfoCommand(app);
  af::app::registerPhantomCommand(app);
  af::app::registerCarmCommand(app);
  af::app::registerDemoCommand(app);
  af::app::registerRenderCommand(app);
  af::app::registerSegmentCommand(app);
  af::app::registerDrrCommand(app);
  af::app::registerFluoroCommand(app);
  af::app::registerRegisterCommand(app);
  af::app::registerVrCommand(app);
  af::app::registerMprCommand(app);
  af::app::registerEndoscopeCommand(app);
  af::app::registerPickCommand(app);
  af::app::registerFlyCommand(app);
  af::app::registerAnalyzeCommand(app);
  af::app::registerMotionCheckCommand(app);
  if (argc > 1 && argv[1][0] != '-') {
    // CLI11 would only say "a subcommand is required": name the word it did not know.
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::fprintf(stderr, "angiofuse: error: unknown command '%s' (commands: %s)\n", argv[1], names.c_str());
      return 2;
    }
  }
  af::app::refuseEmptyAndNonFiniteValues(app);  // after every command is registered
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 names the option and the problem; --help exits 0 through here too.
    return app.exit(e);
  } catch (const af::app::CommandError& e) {
    std::fprintf(stderr, "angiofuse: error: %s\n", e.what());
    return e.exitCode;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "angiofuse: internal error: %s\n", e.what());
    return 70;
  }
  return 0;
}
