# A tiny external project: the reference simulator and the scenario loader of an INSTALLED
# subsim, found with find_package (tests/consumer/consumer_tests.cmake builds and runs it).
cmake_minimum_required(VERSION 3.18)
project(subsim_consumer_common LANGUAGES C)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

find_package(subsim 0.1 CONFIG REQUIRED COMPONENTS common io)

add_executable(consumer_common main.c)
target_compile_options(consumer_common PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(consumer_common PRIVATE subsim::common subsim::io)
