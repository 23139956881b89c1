#pragma once
/// \file cli_help.h
/// Help around the parser: examples and exit codes in every --help, `shadowvol help CMD`, and
/// "did you mean" for misspelt commands and options (the nearest name by edit distance).
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace sv::cli {

/// Edit distance: insertions, deletions, substitutions and swaps of two neighbouring characters
/// count one each (the optimal string alignment distance).
int editDistance(const std::string& a, const std::string& b);

/// The candidate nearest to `word` when it is near enough to be a slip (at most 2 edits, and
/// fewer than half the word's length; leading dashes are not counted), else "". Ties: the
/// first candidate.
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

/// Give the app and each of its subcommands a footer: two or three examples and the exit codes.
void addHelpFooters(CLI::App& app);

/// Handle what CLI11 does not before parsing: `shadowvol help [CMD]` (prints the help, exit 0)
/// and an unknown command (with a suggestion, exit 2). Returns -1 when the parser should go on.
int preParse(CLI::App& app, const std::vector<std::string>& args);

/// The one-line message of a parse error: an unknown option with its nearest option, else
/// CLI11's message; either way pointing to the subcommand's own help.
std::string parseErrorMessage(CLI::App& app, const std::vector<std::string>& args, const CLI::ParseError& e);

}  // namespace sv::cli
