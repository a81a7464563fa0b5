// The minipbrt peer of benchmarks/speed.py: parse one pbrt-v3 file with minipbrt's Loader
// (https://github.com/vilya/minipbrt, a single .cpp/.h) and print, as one JSON line, the seconds that
// load() took, wall and CPU (file reading and parsing; the scene's teardown is not counted), the number of shapes and of
// triangles in its triangle meshes, so that the parse can be checked against ours.
//
// Built by speed.py: g++ -O2 -std=c++11 -I<minipbrt> minipbrt_driver.cpp <minipbrt>/minipbrt.cpp
#include <chrono>
#include <ctime>
#include <cstdio>

#include "minipbrt.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s FILE.pbrt\n", argv[0]);
    return 2;
  }
  std::clock_t cpu_start = std::clock();
  auto start = std::chrono::steady_clock::now();
  minipbrt::Loader loader;
  bool ok = loader.load(argv[1]);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  if (!ok) {
    const minipbrt::Error* err = loader.error();
    std::fprintf(stderr, "%s:%lld: %s\n", err ? err->filename() : argv[1],
                 err ? static_cast<long long>(err->line()) : 0LL, err ? err->message() : "load failed");
    return 1;
  }
  const minipbrt::Scene* scene = loader.borrow_scene();
  unsigned long long triangles = 0;
  for (const minipbrt::Shape* shape : scene->shapes) {
    if (shape->type() == minipbrt::ShapeType::TriangleMesh) {
      triangles += static_cast<const minipbrt::TriangleMesh*>(shape)->num_indices / 3;
    }
  }
  std::printf("{\"seconds\": %.9f, \"cpu_seconds\": %.9f, \"shapes\": %zu, \"triangles\": %llu}\n", seconds,
              cpu_seconds, scene->shapes.size(), triangles);
  return 0;
}
