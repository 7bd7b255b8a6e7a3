// SPDX-License-Identifier: MIT
// The errors softlab throws, one class per exit status (docs/reliability.md "Exit status"); every layer throws
// these and no others, and only the programs' main() turns them into a message and a status.
#pragma once

#include <stdexcept>

namespace softlab {

// The base of every error softlab throws, so that one handler takes them all.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input: a file, a scene field, a value out of range, a limit passed. The message names the
// file and line, or the field. Exit status 1.
class InputError : public Error {
 public:
  using Error::Error;
};

// Bad usage: options that contradict each other or an output that is also an input. Exit 2,
// the status of an option the parser itself refuses.
class UsageError : public Error {
 public:
  using Error::Error;
};

// A simulation that cannot go on (a blow-up, a measure that is not finite) stops with this; its
// message names the frame, the body, the point and the quantity where they are known. Exit 3.
class SimulationError : public Error {
 public:
  using Error::Error;
};

// A file that could not be written (a full disk, an unwritable folder, a target that is a
// device or a link softlab will not follow): not the user's input, so its own status, 5.
class IoError : public Error {
 public:
  using Error::Error;
};

// A broken invariant of softlab's own code (a function called outside its contract): a bug, never
// the user's doing. Exit 70.
class InternalError : public Error {
 public:
  using Error::Error;
};

}  // namespace softlab
