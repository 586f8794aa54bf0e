# Planted: a test of the task wing links the command line's library.
agrl_add_test(bad_test
  SOURCES task/bad_test.cc
  LIBS agrl_test_support agrl_app_lib)
