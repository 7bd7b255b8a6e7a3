// SPDX-License-Identifier: MIT
// A scan of a scene's TOML text before toml++ parses it: how deep its tables, arrays, inline
// tables and dotted keys nest. toml++ builds (and frees) nested tables by recursion, so a dotted
// key of 30,000 components overflows the stack; this scan is a loop and refuses such a text with
// its line.
#pragma once

#include <string_view>

namespace softlab::inline solver {

// Throws InputError "NAME:LINE: ... nests N deep; at most LIMIT" when any point of the text lies
// deeper than `limit` (the key_depth limit when 0): a table header's components, a key's dotted
// components and every open array or inline table count one each.
void check_toml_nesting(std::string_view text, std::string_view name, int limit = 0);

}  // namespace softlab::solver
