// The entry point every fuzz target defines (libFuzzer's): one input, any bytes. It returns 0;
// an input the reader mishandles (an exception other than the reader's documented bad-input
// errors, a crash, a sanitizer report) aborts.
#pragma once

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
