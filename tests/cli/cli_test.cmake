# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
# End-to-end tests of the kinema command-line tool (KINEMA): outputs against the lecture's worked
# examples, and the exit status and message of bad input.
set(failures 0)

# expect(RC <status> OUT <regex> ERR <regex> ARGS <arguments...>)
function(expect)
  cmake_parse_arguments(E "" "RC;OUT;ERR" "ARGS" ${ARGN})
  execute_process(COMMAND ${KINEMA} ${E_ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(ok TRUE)
  if(NOT rc EQUAL E_RC)
    set(ok FALSE)
  endif()
  if(DEFINED E_OUT AND NOT out MATCHES "${E_OUT}")
    set(ok FALSE)
  endif()
  if(DEFINED E_ERR AND NOT err MATCHES "${E_ERR}")
    set(ok FALSE)
  endif()
  if(ok)
    message(STATUS "ok: kinema ${E_ARGS}")
  else()
    message(SEND_ERROR "FAILED: kinema ${E_ARGS}\n  status ${rc} (expected ${E_RC})\n  stdout: ${out}\n  stderr: ${err}")
  endif()
endfunction()

expect(RC 0 OUT "curve" ARGS --help)
expect(RC 0 OUT "catmull-rom.*\\[k_p, k_n\\]" ARGS curve --help)
# The lecture's Bezier example: c(0) = p0, c(0.2) = (140.352, 200.96), c(1) = p3.
expect(RC 0 OUT "\"points\":\\[\\[100.0,260.0\\],\\[140.352,200.96\\],\\[404.0,260.0\\]\\]"
       ARGS curve bezier --points "100,260 160,85 255,345 404,260" --at 0,0.2,1)
expect(RC 0 OUT "^\\{\"type\":\"bezier\"" ARGS curve bezier --points "100,260 160,85 255,345 404,260" --at 0.5)
# The lecture's ball: x = 2.6 at t = 0.6 (y = 1.6 by the formula; see docs/curves.md).
expect(RC 0 OUT "\"points\":\\[\\[2.6,1.6\\]\\]" ARGS curve linear --points "0:2,4 1:3,0" --at 0.6)
# The lecture's cubic y = -1 - 7/2 x + 3/2 x^3: 4 at x = 2; through four of its points, 29 at x = 3.
expect(RC 0 OUT "\\[2.0,4.0\\]" ARGS curve polynomial --coefficients -1,-3.5,0,1.5 --at 2)
expect(RC 0 OUT "\\[3.0,29.0\\]" ARGS curve polynomial --points "0,-1 1,-3 2,4 -1,1" --at 3)
# Catmull-Rom passes through its points; uniform cubic B-spline at its domain start is (p0 + 4 p1 + p2)/6.
expect(RC 0 OUT "\\[\\[0.0,0.0\\],\\[1.0,2.0\\],\\[3.0,2.5\\]\\]" ARGS curve catmull-rom --points "0,0 1,2 3,2.5" --at 0,1,2)
expect(RC 0 OUT "\\[1.0,1.33333333333333,0.0\\]" ARGS curve bspline --points "0,0,0 1,2,0 2,0,0 3,1,0" --at 3)
expect(RC 0 OUT "\"length\":4.2426406871192[0-9]*,.*\\[1.4999999999999[0-9]*,1.4999999999999[0-9]*\\]" ARGS curve bezier --points "0,0 1,1 2.5,2.5 3,3" --at 0,0.5,1 --arc-length)
expect(RC 0 OUT "\\[0.5,0.5\\]" ARGS curve hermite --points "0,0 1,1" --tangents "1,1 1,1" --at 0.5)
expect(RC 0 OUT "derivatives" ARGS curve bezier --points "0,0 1,1 2,0 3,3 4,4 5,1 6,2" --continuity C2 --at 0,1.5 --derivatives)

# Bad input: the argument is named and the status is 2.
expect(RC 2 ERR "--points: point 1 .*not a number" ARGS curve catmull-rom --points "0,0 1,x" --at 0)
expect(RC 2 ERR "--points: .*at least 2" ARGS curve bezier --points "0,0" --at 0)
expect(RC 2 ERR "--knots: knots must not decrease: knot 4" ARGS curve bspline --points "0,0 1,1 2,0 3,1" --knots 0,1,2,3,2,5,6,7 --at 3)
expect(RC 2 ERR "--knots: .*needs 8 knots" ARGS curve bspline --points "0,0 1,1 2,0 3,1" --knots 0,1,2 --at 3)
expect(RC 2 ERR "--at: item 1 .*outside the domain \\[3, 4\\]" ARGS curve bspline --points "0,0 1,1 2,0 3,1" --at 3,5)
expect(RC 2 ERR "--at: item 0 .*outside the domain" ARGS curve bezier --points "0,0 1,1" --at 2)
expect(RC 2 ERR "--at: .*not a number" ARGS curve bezier --points "0,0 1,1" --at 0.5,abc)
expect(RC 2 ERR "--tangents" ARGS curve hermite --points "0,0 1,1" --at 0.5)
expect(RC 2 ERR "--alpha" ARGS curve catmull-rom --points "0,0 1,1 2,2" --alpha 3 --at 0.5)
expect(RC 2 ERR "--points: point 1 .*3 coordinates but point 0 has 2" ARGS curve bezier --points "0,0 1,1,1" --at 0.5)
expect(RC 2 ERR "nan.*not a finite number" ARGS curve bezier --points "0,0 nan,1" --at 0.5)
expect(RC 2 ERR "--at" ARGS curve bezier --points "0,0 1,1")
expect(RC 2 ERR "--points: the curve's length overflows" ARGS curve bezier --points "0,0 1e300,-1e300 -1e300,1e300 1,1" --at 0.5 --arc-length)
expect(RC 2 ERR "foo" ARGS curve foo --at 1)
expect(RC 2 ARGS)
