#pragma once
// A fault a test can inject into a reused batch worker (tools/cmd_batch_worker.cpp), so that
// "a worker that crashes or hangs costs one file" can be tested. Compiled in only by the test
// build of the executable (`sightline_test_hooks`, SIGHTLINE_WORKER_TEST_HOOKS); in `sightline`
// this does nothing whatever the environment says.
//
// Test build: SIGHTLINE_TEST_WORKER_FAULT=crash:NAME makes the worker die of SIGSEGV when handed
// the input whose file name is NAME; hang:NAME makes it sleep until killed. Only the worker
// honours it: the same input planned alone (`sightline plan`) is unaffected.
#include <string>

namespace sightline::cli {

void inject_worker_fault(const std::string& input);

}  // namespace sightline::cli
