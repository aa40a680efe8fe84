#pragma once
// The toonamp CLI's help: one text per command (`toonamp clip --help`, `toonamp help clip`) and
// all of them together (`toonamp --help`). Every option is listed with its range and default,
// and an option that does nothing without another says which.

#include <string>

namespace toonamp::cli {

// Takes a command's name (render, sheet, clip, bake, style, version); returns its help, or "" for a
// name that is no command.
std::string command_help(const std::string& command);

// Every command's help, the environment variables and the exit codes.
std::string full_help();

}  // namespace toonamp::cli
