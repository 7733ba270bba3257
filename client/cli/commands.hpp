#pragma once
// The `vfreg` subcommands. Each adds itself to the app and runs when chosen.

#include <CLI/CLI.hpp>
#include <functional>

#include "cli_common.hpp"

namespace vfreg::cli {

using Run = std::function<int()>;

// vfreg register --fixed X --moving Y [--mode rigid|affine|nonrigid] ... --out MOVED
Run add_register(CLI::App& app, const GlobalOptions& global);
// vfreg phantom --out-dir D [--seed S] [...] | --family dome|lobes --member-seed N
Run add_phantom(CLI::App& app, const GlobalOptions& global);
// vfreg eval curve --curve C --truth GT
Run add_eval(CLI::App& app, const GlobalOptions& global);
// vfreg model create NAME --mesh M [--laser-scan LS] --curve C ... | list | show NAME | delete NAME
Run add_model(CLI::App& app, const GlobalOptions& global);
// vfreg fixture update NAME --scan EXPLORATION ... | get NAME [--version V] ... | watch NAME
Run add_fixture(CLI::App& app, const GlobalOptions& global);
// vfreg health (with --server)
Run add_health(CLI::App& app, const GlobalOptions& global);

}  // namespace vfreg::cli
