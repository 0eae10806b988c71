# A tiny external project: a subsim submarine in the consumer's own ODE world, against an
# INSTALLED subsim found with find_package(subsim COMPONENTS ode).
cmake_minimum_required(VERSION 3.18)
project(subsim_consumer_ode LANGUAGES C)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

find_package(subsim 0.1 CONFIG REQUIRED COMPONENTS ode)

add_executable(consumer_ode main.c)
target_compile_options(consumer_ode PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(consumer_ode PRIVATE subsim::ode)   # brings subsim::common and ODE
