// The lightest C++ process, the yardstick of the start-up benchmarks (startup_benchmarks.cpp):
// built with the project's compiler and flags and linked the same way as whirlbench (the C++
// runtime as a shared library), it prints one line as `whirlbench --version` does and exits. Its
// CPU time is what any such process costs on the machine (exec, the dynamic loader, libc and
// libstdc++ set-up, exit); whirlbench's start-up is what it costs beyond this.
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  const std::string line = std::string("baseline ") + (argc > 1 ? argv[1] : "");
  std::printf("%s\n", line.c_str());
  return 0;
}
