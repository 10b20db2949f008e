# Run by ctest after the doctest cases are added (tests/CMakeLists.txt, TEST_INCLUDE_FILES):
# labels "sanitize" every unit test but the long physics runs named here, which repeat,
# at a larger n or over more steps, code paths that shorter tests run. The label is the
# sanitizer pass of CI (tools/test.sh --sanitize -L sanitize, .ci/run): every reader and
# writer, the cycle and ensemble directories, the options and the error paths are in it.
# The runs left out take minutes each under ASan+UBSan at -O1, where Eigen's code runs
# 40-90 times slower than in Release (the moduli cases below: 9 CPU s against more than
# 340); with them the stage would not fit its bound in .ci/run (README, "CI budget").
# tools/test.sh --sanitize without -L runs them too.
set(granpack_unsanitized_units
  "protocol: A, C, D at n = 200"
  "protocol: B at n = 150"
  "protocol: C interrupted in its"
  "protocol: a dense gas"
  "newton: a loaded grain on too few contacts"
  "newton: auto for mu = 0 takes a sqrt(10) step"
  "newton: Newton and DEM reach the same state"
  "newton: a decompression step"
  "newton: a frictionless isostatic packing"
  "force bounds: a D packing's own forces"
  "force bounds: an interrupt stops them"
  "minimize: L-BFGS takes a random packing"
  # Each takes minutes under ASan at -O1 (160 s and more on one idle core):
  "dem: the least mean stress of a run tells a collapse"
  "dem: unloaded at I <= 1e-5, a D network collapses"
  "cycle: auto's carried switch tolerance"
  # Each prepares an A packing (n = 100) in its own process: 9 CPU s in Release, more than
  # 340 under ASan at -O1; the moduli code is run by the lattice and stick cases.
  "moduli: diagonal entries against central differences of strained equilibria (mu = 0)"
  "moduli: below the Voigt bounds")
foreach(test IN LISTS granpack_unit_tests)
  set(sanitized TRUE)
  foreach(prefix IN LISTS granpack_unsanitized_units)
    string(FIND "${test}" "${prefix}" at)
    if(at EQUAL 0)
      set(sanitized FALSE)
    endif()
  endforeach()
  if(sanitized)
    set_tests_properties("${test}" PROPERTIES LABELS sanitize)
  endif()
endforeach()
