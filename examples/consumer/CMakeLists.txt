# A project outside the mova tree that uses the installed package.
cmake_minimum_required(VERSION 3.20)
project(mova_consumer LANGUAGES CXX)
find_package(mova 0.1 REQUIRED)
add_executable(mova_consumer main.cpp)
target_link_libraries(mova_consumer PRIVATE mova::mova)
