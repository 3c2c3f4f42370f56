// The readers' one number parser and their shared text helpers.
//
// Numbers are read with std::from_chars, so a scene means the same in every locale. A number
// that is not finite (inf, nan) or that overflows a double is refused with a located message;
// one that underflows reads as zero, as every C library has always read it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "csg/base/source_loc.h"

namespace csgrt {

enum class NumberStatus { kOk, kMalformed, kOutOfRange, kNotFinite };

// The whole of `text` as a double (an optional leading '+' or '-', then what from_chars takes).
NumberStatus ScanNumber(std::string_view text, double* out);

// The whole of `text` as a finite double; otherwise an InputError at `where`:
// "expected a number for WHAT, found "x"" or "expected a finite number for WHAT, found ...".
double ParseNumber(std::string_view text, const SourceLoc& where, std::string_view what);

// A whole number in [0, max]; otherwise an InputError at `where` naming `what`.
uint64_t ParseCount(std::string_view text, const SourceLoc& where, std::string_view what,
                    uint64_t max = UINT64_MAX);

// A whole number (optionally signed) in [min, max].
int64_t ParseInteger(std::string_view text, const SourceLoc& where, std::string_view what,
                     int64_t min, int64_t max);

// The shortest text that reads back as the same double ("0.1", "1e+300", "inf").
std::string FormatNumber(double d);

// A token as quoted in error messages: "text", cut after 60 characters, control characters
// shown as '?'.
std::string Quote(std::string_view s);

// ASCII lower case (file extensions, colour names).
std::string Lower(std::string_view s);

}  // namespace csgrt
