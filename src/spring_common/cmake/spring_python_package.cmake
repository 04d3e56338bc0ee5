# spring_python_package(): the catkin boilerplate shared by the workspace's Python packages.
#  - every executable in nodes/*.py and every rostest client in test/ros/*.py is registered with
#    catkin_install_python, so that devel/lib/<pkg>/ gets relays run by the venv's interpreter;
#  - launch/ and config/ are installed;
#  - with CATKIN_ENABLE_TESTING, every test/ros/*.test becomes an add_rostest() target.
# The globs use CONFIGURE_DEPENDS: adding a node or a test re-runs CMake at the next build.
macro(spring_python_package)
  file(GLOB _spring_programs CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/nodes/*.py ${PROJECT_SOURCE_DIR}/test/ros/*.py)
  if(_spring_programs)
    catkin_install_python(PROGRAMS ${_spring_programs}
                          DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endif()
  foreach(_spring_dir launch config)
    if(EXISTS ${PROJECT_SOURCE_DIR}/${_spring_dir})
      install(DIRECTORY ${_spring_dir} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
    endif()
  endforeach()
  if(CATKIN_ENABLE_TESTING)
    find_package(rostest REQUIRED)
    file(GLOB _spring_rostests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/ros/*.test)
    foreach(_spring_test ${_spring_rostests})
      add_rostest(${_spring_test})
    endforeach()
  endif()
endmacro()
