# A tiny external project in C: a subsim submarine in a Bullet world (the adapter's C helper
# world), against an INSTALLED subsim found with find_package(subsim COMPONENTS bullet). The
# adapter is C++ inside; the consumer needs no C++ compiler.
cmake_minimum_required(VERSION 3.18)
project(subsim_consumer_bullet LANGUAGES C)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

find_package(subsim 0.1 CONFIG REQUIRED COMPONENTS bullet)

add_executable(consumer_bullet main.c)
target_compile_options(consumer_bullet PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(consumer_bullet PRIVATE subsim::bullet)
