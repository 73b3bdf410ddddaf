#pragma once
// Each `sightline` sub-command lives in its own file and registers itself here.
#include <CLI/CLI.hpp>
#include <functional>

namespace sightline::app {}

namespace sightline::cli {

// The commands are thin over the front-end layer (app/): its jobs, flags and queries are used
// unqualified.
using namespace sightline::app;

// Exit codes shared by every command.
constexpr int kExitOk = 0;
constexpr int kExitInputFailure = 1;
constexpr int kExitUsage = 2;
// batch: some inputs failed or timed out (the others are done).
constexpr int kExitSomeFailed = 3;

// A registered command: `run` is called after parsing when its sub-command was chosen and
// returns the process exit code.
using CommandRunner = std::function<int()>;

// (commands are declared here, one line each)
void register_info(CLI::App& app, CommandRunner& runner);        // tools/cmd_info.cpp
void register_visibility(CLI::App& app, CommandRunner& runner);  // tools/cmd_visibility.cpp
void register_bench(CLI::App& app, CommandRunner& runner);       // tools/cmd_bench.cpp
void register_bench_plan(CLI::App& bench, CommandRunner& runner);  // tools/cmd_bench_plan.cpp
void register_plan(CLI::App& app, CommandRunner& runner);        // tools/cmd_plan.cpp
void register_render(CLI::App& app, CommandRunner& runner);      // tools/cmd_render.cpp
void register_batch(CLI::App& app, CommandRunner& runner);       // tools/cmd_batch.cpp
void register_batch_merge(CLI::App& app, CommandRunner& runner); // tools/cmd_batch_merge.cpp
void register_export(CLI::App& app, CommandRunner& runner);      // tools/cmd_export.cpp
void register_audit(CLI::App& app, CommandRunner& runner);       // tools/cmd_audit.cpp
void register_batch_worker(CLI::App& app, CommandRunner& runner);  // tools/cmd_batch_worker.cpp

}  // namespace sightline::cli
