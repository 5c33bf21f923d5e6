# A project that uses an installed bispec, as a user's would (tests/downstream/run.sh configures it
# against `cmake --install` output):
#   cmake -S tests/downstream -B build-consumer -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.18)
project(bispec_consumer LANGUAGES C CXX)
find_package(bispec 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE bispec::core)
