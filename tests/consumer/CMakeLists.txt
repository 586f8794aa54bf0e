# A project of agrl's users: built against the installed package only
# (find_package(agrl)), run by tests/install/install_test.sh.
cmake_minimum_required(VERSION 3.22)
project(agrl_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(agrl 0.1 REQUIRED)
add_executable(consumer main.cc)
# No instruction-set flags here: agrl::fsa and agrl::sim bring them.
target_link_libraries(consumer PRIVATE agrl::fsa agrl::sim)
