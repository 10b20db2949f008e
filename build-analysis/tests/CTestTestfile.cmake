# CMake generated Testfile for 
# Source directory: /work/main/tests
# Build directory: /work/main/build-analysis/tests
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
include("/work/main/build-analysis/tests/granpack_tests_include-b858cb2.cmake")
