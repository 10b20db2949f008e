# Run by ctest after the doctest cases are added (tests/CMakeLists.txt, TEST_INCLUDE_FILES):
# labels "sanitize" every unit test but the long physics runs named here, which repeat,
# at a larger n or over more steps, code paths that shorter tests run. The label is the
# sanitizer pass of CI (tools/test.sh --sanitize -L sanitize, .ci/run): every reader and
# writer, the cycle and ensemble directories, the options and the error paths are in it.
# The runs left out take minutes each under ASan+UBSan at -O1, where Eigen's code runs
# about 20 times slower than in Release (40-90 times before Eigen's assertions were
# compiled out and libFuzzer's coverage kept to the readers: tools/test.sh); with them
# the stage would not fit its bound in .ci/run (README, "CI budget").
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
  "moduli: below the Voigt bounds"
  # Each a DEM preparation (n = 80 to 150) or a Newton run from one, 40 CPU s and more
  # under ASan+UBSan at -O1 (the compression step: 43 against 1.9 in Release; the others
  # 190-710 s on the loaded 2-core machine): the code paths are run by shorter cases,
  # the preparation's checkpoints and resume by cli.prepare_resume, the auto solver and
  # its switch tolerance by cli.cycle_resume (--solver auto, --switch-tol), the tap and
  # its agitation by "protocol: a tap dilates homogeneously", the Newton step by the
  # lattice and rattler-rich cases.
  "protocol: a preparation stopped by its step budget resumes"
  "protocol: C's free agitation runs at its own mu"
  "newton: a compression step closes new contacts"
  "newton: relax --solver auto from a DEM state at 1e-2"
  "newton: auto caps every attempt but the last"
  "cycle: a level's auto starts at the switch tolerance carried")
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
