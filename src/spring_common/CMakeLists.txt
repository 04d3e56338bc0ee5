cmake_minimum_required(VERSION 3.10)
project(spring_common)
find_package(catkin REQUIRED)
catkin_python_setup()
# Exports spring_python_package() to every package that finds spring_common.
catkin_package(CFG_EXTRAS spring_python_package.cmake)
include(cmake/spring_python_package.cmake)
spring_python_package()
