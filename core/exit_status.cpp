// SPDX-License-Identifier: MIT
#include "core/exit_status.hpp"

#include "core/activity.hpp"
#include "core/errors.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>
#include <string>

namespace softlab {

int report_current_exception(const char* program) {
  try {
    throw;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: usage: %s\n", program, e.what());
    return 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 1;
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "%s: simulation stopped: %s\n", program, e.what());
    return 3;
  } catch (const IoError& e) {
    std::fprintf(stderr, "%s: I/O error: %s\n", program, e.what());
    return 5;
  } catch (const InternalError& e) {
    std::fprintf(stderr, "%s: internal error: %s (a bug in softlab: please report it with the command that led here)\n",
                 program, e.what());
    return 70;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "%s: I/O error: %s\n", program, e.what());
    return 5;
  } catch (const std::bad_alloc&) {
    const std::string during = Activity::failed_during();
    std::fprintf(stderr,
                 "%s: error: out of memory%s%s (a smaller input, or a lower --limit, stops this before it starts)\n",
                 program, during.empty() ? "" : " while ", during.c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace softlab
