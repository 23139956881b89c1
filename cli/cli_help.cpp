/// \file cli_help.cpp
/// Examples, exit codes, `help CMD` and suggestions (see cli_help.h).
#include "cli_help.h"

#include <algorithm>
#include <iostream>
#include <map>

#include "commands.h"

namespace sv::cli {
namespace {

/// A misspelling is at most this many edits away.
constexpr int kMaxSlipEdits = 2;

const char* const kExitCodes =
    "Exit codes:\n"
    "  0    ok\n"
    "  2    bad command line (also: an output that is an input, an output name of the wrong format)\n"
    "  3    input file unusable: missing, unreadable, not STEP, truncated, no usable face\n"
    "  4    partial: some faces not converted or not finished; the outputs are written and say which\n"
    "  5    an output could not be written (nothing is left at its path)\n"
    "  6    --timeout ran out while the model was being read (no output)\n"
    "  130  interrupted by Ctrl-C (no output)\n"
    "With --report, the report's \"status\" is ok, partial, timed_out or cancelled for 0, 4, 6 and 130.";

/// Examples of every subcommand: each is a valid command line (tests/cli/help_test.cpp runs
/// them on a missing model and expects the missing-file error, not a usage error).
const std::map<std::string, std::vector<std::string>>& examples() {
  static const std::map<std::string, std::vector<std::string>> e = {
      {"info", {"shadowvol info part.step", "shadowvol info part.step --json"}},
      {"silhouettes",
       {"shadowvol silhouettes part.step --light dir:-0.3,-0.5,-0.8 -o part_curves.step",
        "shadowvol silhouettes part.step --light dir:0,0,-1 --light point:100,50,200 -o curves.step --report curves.json"}},
      {"volume",
       {"shadowvol volume part.step --light dir:-0.3,-0.5,-0.8 -o part_shadow.step --report part_shadow.json",
        "shadowvol volume part.step --light point:100,50,200 --with-model -o scene.step",
        "shadowvol volume part.step --light dir:0,0,-1 --clip-box -500,-500,-100,500,500,300 -o clipped.step"}},
      {"render",
       {"shadowvol render part.step --light dir:-0.3,-0.5,-0.8 -o part.png",
        "shadowvol render part.step --light dir:-0.3,-0.5,-0.8 --eye 400,-300,250 --target 0,0,0 --size 800x600 -o view.png "
        "--shadow-mask mask.png",
        "shadowvol render part.step --light dir:-0.3,-0.5,-0.8 --volumes part_shadow.step -o part.png"}},
      {"access",
       {"shadowvol access part.step --dir dir:0,0,-1 -o part_access.step --report part_access.json",
        "shadowvol access part.step --dir dir:0,0,-1 --mould --draft-angle 1 -o mould.step",
        "shadowvol access part.step --search -o best_pull.step"}},
  };
  return e;
}

std::vector<std::string> subcommandNames(CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) names.push_back(sub->get_name());
  return names;
}

CLI::App* subcommandNamed(CLI::App& app, const std::string& name) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    if (sub->get_name() == name) return sub;
  return nullptr;
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string n = nearest(word, candidates);
  return n.empty() ? std::string() : "; did you mean '" + n + "'?";
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

int editDistance(const std::string& a, const std::string& b) {
  // d[i][j]: distance between the first i characters of a and the first j of b.
  std::vector<std::vector<int>> d(a.size() + 1, std::vector<int>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  // Options are compared without their leading dashes (which every candidate shares).
  auto bare = [](const std::string& s) { return s.substr(std::min(s.find_first_not_of('-'), s.size())); };
  const std::string w = bare(word);
  std::string best;
  int bestDistance = kMaxSlipEdits + 1;
  for (const std::string& c : candidates) {
    const int d = editDistance(w, bare(c));
    if (d < bestDistance && 2 * d < static_cast<int>(w.size())) {
      best = c;
      bestDistance = d;
    }
  }
  return best;
}

void addHelpFooters(CLI::App& app) {
  app.footer("Run 'shadowvol help COMMAND' (or 'shadowvol COMMAND --help') for a command's options and examples.\n\n" +
             std::string(kExitCodes));
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    std::string text = "Examples:\n";
    const auto it = examples().find(sub->get_name());
    if (it != examples().end())
      for (const std::string& line : it->second) text += "  " + line + "\n";
    sub->footer(text + "\n" + kExitCodes);
  }
}

int preParse(CLI::App& app, const std::vector<std::string>& args) {
  if (args.empty()) return -1;
  const std::vector<std::string> names = subcommandNames(app);
  if (args[0] == "help") {
    if (args.size() == 1) {
      std::cout << app.help();
      return kExitOk;
    }
    if (CLI::App* sub = subcommandNamed(app, args[1])) {
      std::cout << sub->help(app.get_name());
      return kExitOk;
    }
    reportError("help: no command '" + args[1] + "'" + didYouMean(args[1], names) + " (commands: " + joined(names) + ")");
    return kExitUsage;
  }
  if (args[0].empty() || args[0][0] == '-' || subcommandNamed(app, args[0])) return -1;
  reportError("'" + args[0] + "' is not a shadowvol command" + didYouMean(args[0], names) + " (commands: " + joined(names) +
              "; see shadowvol --help)");
  return kExitUsage;
}

std::string parseErrorMessage(CLI::App& app, const std::vector<std::string>& args, const CLI::ParseError& e) {
  CLI::App* sub = args.empty() ? nullptr : subcommandNamed(app, args[0]);
  if (!sub) {
    if (args.empty()) return "no command: give one of " + joined(subcommandNames(app)) + " (see shadowvol --help)";
    return std::string(e.what()) + " (see shadowvol --help)";
  }
  const std::string name = sub->get_name(), help = " (see shadowvol " + name + " --help)";
  // An unknown long option, with the nearest of the subcommand's own.
  std::vector<std::string> known{"--help"};
  for (const CLI::Option* o : sub->get_options())
    for (const std::string& l : o->get_lnames()) known.push_back("--" + l);
  for (size_t i = 1; i < args.size() && args[i] != "--"; ++i) {
    if (args[i].rfind("--", 0) != 0 || args[i].size() < 3) continue;
    const std::string option = args[i].substr(0, args[i].find('='));
    if (std::find(known.begin(), known.end(), option) != known.end()) continue;
    return name + ": unknown option '" + option + "'" + didYouMean(option, known) + help;
  }
  return name + ": " + e.what() + help;
}

}  // namespace sv::cli
