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

# --- key-frame animation: kinema sample and kinema convert -------------------------------------
# The lecture's ball as a clip file: (2.6, 1.6) at t = 0.6 with linear keys (see docs/curves.md).
expect(RC 0 OUT "\"values\":\\[\\[2.6,1.5999999,0.0\\]\\]" ARGS sample ${SCENES}/clips/lecture-ball.json --at 0.6)
expect(RC 0 OUT "\"times\":\\[0.0,0.5,1.0\\]" ARGS sample ${SCENES}/clips/lecture-ball.json --fps 2)
expect(RC 0 OUT "sample" ARGS sample --help)
expect(RC 2 ERR "give the times with --at" ARGS sample ${SCENES}/clips/lecture-ball.json)
expect(RC 2 ERR "no-such.json: cannot open the file" ARGS sample no-such.json --at 0)
expect(RC 2 ERR "--at: item 1" ARGS sample ${SCENES}/clips/lecture-ball.json --at 0,x)

# reference_times(JSON OUT): a reference file's "times" as "t0,t1,..." for --at.
function(reference_times text out)
  string(JSON count LENGTH "${text}" times)
  math(EXPR last "${count} - 1")
  set(times "")
  foreach(i RANGE ${last})
    string(JSON t GET "${text}" times ${i})
    list(APPEND times "${t}")
  endforeach()
  list(JOIN times "," joined)
  set(${out} "${joined}" PARENT_SCOPE)
endfunction()

# expect_agrees(MODEL REFERENCE OUTPUT TOLERANCE ARGS... [COMPARE_ARGS ...]): kinema ARGS writes
# OUTPUT, which compare_samples finds within TOLERANCE of REFERENCE (given COMPARE_ARGS too).
function(expect_agrees model ref output tolerance)
  cmake_parse_arguments(A "" "" "COMPARE_ARGS" ${ARGN})
  execute_process(COMMAND ${KINEMA} ${A_UNPARSED_ARGUMENTS} RESULT_VARIABLE rc OUTPUT_FILE ${output} ERROR_VARIABLE err)
  execute_process(COMMAND ${COMPARE} ${ref} ${output} ${tolerance} ${A_COMPARE_ARGS} RESULT_VARIABLE same OUTPUT_VARIABLE report ERROR_VARIABLE why)
  list(GET A_UNPARSED_ARGUMENTS 0 command)
  if(rc EQUAL 0 AND same EQUAL 0)
    message(STATUS "ok: kinema ${command} ${model} agrees with three.js: ${report}")
  else()
    message(SEND_ERROR "FAILED: kinema ${command} ${model}: status ${rc} ${err}\n${report}${why}")
  endif()
endfunction()

# Every glTF reference of ../shared/data: kinema sample at the reference's times must agree with
# three.js within 1e-5 (compare_samples treats q and -q as equal).
if(NOT EXISTS "${SHARED}/gltf")
  message(SEND_ERROR "FAILED: ${SHARED}/gltf is missing: these tests need ../shared/data beside the checkout")
endif()
foreach(model InterpolationTest AnimatedCube BoxAnimated AnimatedMorphCube)
  set(ref "${SHARED}/gltf/${model}/reference_samples.json")
  file(READ "${ref}" ref_text)
  reference_times("${ref_text}" at)
  file(GLOB gltf "${SHARED}/gltf/${model}/*.gltf")
  expect_agrees(${model} ${ref} ${TMP}/${model}.json 1e-5 sample ${gltf} --at ${at})
endforeach()

# Conversions, both ways, and their errors (a failed conversion leaves the earlier output alone).
file(REMOVE ${TMP}/ball.gltf ${TMP}/ball.json)
expect(RC 0 ARGS convert ${SCENES}/clips/bouncing-ball.json ${TMP}/ball.gltf)
expect(RC 0 ARGS convert ${TMP}/ball.gltf ${TMP}/ball.json)
expect(RC 0 OUT "\"node\":0,\"name\":\"ball\"" ARGS sample ${TMP}/ball.gltf --at 0.6)
file(WRITE ${TMP}/bad.json "{\"tracks\": [{\"node\": \"a\", \"property\": \"x\", \"type\": \"float\", \"keys\": [{\"time\": 1, \"value\": 1}, {\"time\": 0, \"value\": 2}]}]}")
file(READ ${TMP}/ball.gltf before)
expect(RC 2 ERR "bad.json: tracks\\[0\\]: keys\\[1\\].time: keys must be in time order" ARGS convert ${TMP}/bad.json ${TMP}/ball.gltf)
file(READ ${TMP}/ball.gltf after)
if(NOT before STREQUAL after)
  message(SEND_ERROR "FAILED: a failed conversion changed the earlier output")
endif()
expect(RC 2 ERR "has 9 animations; choose one with --clip" ARGS convert ${SHARED}/gltf/InterpolationTest/InterpolationTest.gltf ${TMP}/x.json)
expect(RC 0 ARGS convert ${SHARED}/gltf/InterpolationTest/InterpolationTest.gltf ${TMP}/cubic.json --clip "CubicSpline Rotation")
expect(RC 2 ERR "--clip: .*has no animation named \"Walk\"" ARGS sample ${SHARED}/gltf/InterpolationTest/InterpolationTest.gltf --at 0 --clip Walk)

# --- skeletons and skinning: kinema pose -------------------------------------------------------
# three.js r187's world joint and skinned vertex positions (reference_skinning.json), end to end:
# kinema pose at the reference's times and vertex stride must agree within 1e-5 of the model's size.
# SimpleSkin's keys are not unit quaternions (0.707, 0.707): three.js does not normalise them and
# Kinema does, 1.6e-4 of the model apart between keys (tests/skeleton/skin_test.cpp), so 2e-4 there.
foreach(entry "RiggedSimple;1e-5" "CesiumMan;1e-5" "SimpleSkin;2e-4")
  list(GET entry 0 model)
  list(GET entry 1 tolerance)
  set(ref "${SHARED}/gltf/${model}/reference_skinning.json")
  file(READ "${ref}" ref_text)
  reference_times("${ref_text}" at)
  string(JSON v1 GET "${ref_text}" meshes 0 vertices 1)
  expect_agrees(${model} ${ref} ${TMP}/${model}_pose.json ${tolerance} pose ${SHARED}/gltf/${model}/${model}.gltf --at ${at} --every ${v1})
endforeach()
# Skins round-trip: CesiumMan converted to .glb still poses as three.js does (the same reference).
expect(RC 0 ARGS convert ${SHARED}/gltf/CesiumMan/CesiumMan.gltf ${TMP}/CesiumMan-roundtrip.glb)
file(READ ${SHARED}/gltf/CesiumMan/reference_skinning.json cesium_ref)
reference_times("${cesium_ref}" cesium_at)
string(JSON cesium_v0 GET "${cesium_ref}" meshes 0 vertices 0)
string(JSON cesium_v1 GET "${cesium_ref}" meshes 0 vertices 1)
math(EXPR cesium_every "${cesium_v1} - ${cesium_v0}")
expect_agrees(CesiumMan ${SHARED}/gltf/CesiumMan/reference_skinning.json ${TMP}/CesiumMan-roundtrip_pose.json 1e-5
              pose ${TMP}/CesiumMan-roundtrip.glb --at ${cesium_at} --every ${cesium_every})
expect(RC 0 OUT "\"joints\":..\"name\":\"Bone\"" ARGS pose ${SHARED}/gltf/RiggedSimple/RiggedSimple.gltf --fps 1 --method dual-quaternion --every 40)
expect(RC 0 OUT "pose" ARGS pose --help)
expect(RC 2 ERR "give the times with --at" ARGS pose ${SHARED}/gltf/CesiumMan/CesiumMan.gltf)
expect(RC 2 ERR "AnimatedCube.gltf: the file has no skin" ARGS pose ${SHARED}/gltf/AnimatedCube/AnimatedCube.gltf --at 0)
expect(RC 2 ERR "--method: expected linear or dual-quaternion" ARGS pose ${SHARED}/gltf/CesiumMan/CesiumMan.gltf --at 0 --method cubic)
expect(RC 2 ERR "--every: expected a whole number from 1" ARGS pose ${SHARED}/gltf/CesiumMan/CesiumMan.gltf --at 0 --every 0)
expect(RC 2 ERR "--clip: .*has no animation named \"Walk\"" ARGS pose ${SHARED}/gltf/CesiumMan/CesiumMan.gltf --at 0 --clip Walk)
expect(RC 2 ERR "no-such.gltf" ARGS pose no-such.gltf --at 0)
# A malformed skin: all-zero weights (the WEIGHTS_0 accessor without a buffer view), named with its accessor.
file(READ ${SHARED}/gltf/RiggedSimple/RiggedSimple.gltf rigged)
string(JSON rigged REMOVE "${rigged}" accessors 4 bufferView)
file(MAKE_DIRECTORY ${TMP}/badskin)
file(WRITE ${TMP}/badskin/RiggedSimple.gltf "${rigged}")
file(COPY ${SHARED}/gltf/RiggedSimple/RiggedSimple0.bin DESTINATION ${TMP}/badskin)
expect(RC 2 ERR "RiggedSimple.gltf: meshes\\[0\\].primitives\\[0\\]: attributes.JOINTS_0/WEIGHTS_0 \\(accessors 1, 4\\): vertex 0 influence 0: every weight of the vertex is zero"
       ARGS pose ${TMP}/badskin/RiggedSimple.gltf --at 0)

# --- inverse kinematics: kinema ik ------------------------------------------------------------
# The FABRIK paper's ten-joint chain towards a target out of reach: laid out straight along it, the
# error the distance less the reach (3 - 0.9 = 2.1).
expect(RC 0 OUT "\"reached\":false,.*\"error\":2\\.1[0-9]*,.*\"name\":\"j9\",\"position\":.0\\.9[0-9]*,[-0-9.e]*,0\\.0."
       ARGS ik ${SCENES}/ik/chain10.json --target 3,0,0)
foreach(solver ccd fabrik jacobian-transpose dls sdls)
  expect(RC 0 OUT "\"solver\":\"${solver}\",\"reached\":true" ARGS ik ${SCENES}/ik/chain10.json --target 0.3,0.5,0.2 --solver ${solver})
  expect(RC 0 OUT "\"reached\":true" ARGS ik ${SCENES}/ik/arm.json --target 0.5,1.6,0.3 --solver ${solver})
endforeach()
# With an orientation goal the effector joint takes it (angular error 0 to float precision).
expect(RC 0 OUT "\"reached\":true,.*\"angular_error\":[0-9.e-]*,\"joints\".*\"name\":\"j9\",.*\"rotation\":"
       ARGS ik ${SCENES}/ik/chain10.json --target 0.3,0.5,0.2 --orientation 0,0,0.3826834,0.9238795 --solver dls)
# Two-bone on a 3-4-5 triangle: bones 0.3 and 0.4 up +y, the target 0.5 m along +x; the elbow, bent
# towards the default pole +z, is where the triangle's right angle is: (0.3^2 / 0.5, 0, 0.3 x 0.4 / 0.5).
file(WRITE ${TMP}/ik345.json "{\"format\": \"kinema-ik-chain\", \"version\": 1, \"joints\": [{\"name\": \"hip\"}, {\"name\": \"knee\", \"translation\": [0, 0.3, 0]}, {\"name\": \"ankle\", \"translation\": [0, 0.4, 0]}]}")
expect(RC 0 OUT "\"reached\":true.*\"name\":\"knee\",\"position\":.0\\.1(8|79999)[0-9]*,-?[0-9.e-]*,0\\.2(4|39999)[0-9]*..*\"name\":\"ankle\",\"position\":.0\\.(5|49999)"
       ARGS ik ${TMP}/ik345.json --target 0.5,0,0 --solver two-bone)
# A Y tree: both tips reach their targets at once.
expect(RC 0 OUT "\"solver\":\"sdls\",\"reached\":true" ARGS ik ${SCENES}/ik/tree-y.json --target 0.2,0.8,0.1 --target -0.3,0.7,0 --solver sdls)
expect(RC 0 OUT "\"solver\":\"fabrik\",\"reached\":true" ARGS ik ${SCENES}/ik/tree-y.json --target 0.2,0.8,0.1 --target -0.3,0.7,0 --solver fabrik)
expect(RC 2 OUT "^$" ERR "tree-y.json has 2 end effectors; give as many targets, found 1" ARGS ik ${SCENES}/ik/tree-y.json --target 0.2,0.8,0.1 --solver dls)
expect(RC 2 OUT "^$" ERR "--solver ccd: a tree needs a solver of every effector at once" ARGS ik ${SCENES}/ik/tree-y.json --target 0,1,0 --target 0,1,0 --solver ccd)
expect(RC 0 OUT "ik" ARGS ik --help)
# Bad input: named, status 2, nothing on stdout.
file(WRITE ${TMP}/ik-minmax.json "{\"format\": \"kinema-ik-chain\", \"version\": 1, \"joints\": [{\"name\": \"a\"}, {\"name\": \"b\", \"translation\": [0, 1, 0], \"limit\": {\"hinge\": {\"axis\": [1, 0, 0], \"min\": 2, \"max\": 1}}}, {\"name\": \"c\", \"translation\": [0, 1, 0]}]}")
expect(RC 2 OUT "^$" ERR "ik-minmax.json: joints.1..limit.hinge: min: 2.000000 is above max 1.000000" ARGS ik ${TMP}/ik-minmax.json --target 1,1,0)
file(WRITE ${TMP}/ik-broken.json "{\"format\": \"kinema-ik-chain\",\n \"version\": 1,\n \"joints\": [{\"name\": \"a\"},]}")
expect(RC 2 OUT "^$" ERR "ik-broken.json: not valid JSON at line 3, column" ARGS ik ${TMP}/ik-broken.json --target 1,1,0)
file(WRITE ${TMP}/ik-typo.json "{\"format\": \"kinema-ik-chain\", \"version\": 1, \"joints\": [{\"name\": \"a\"}, {\"name\": \"b\", \"translaton\": [0, 1, 0]}]}")
expect(RC 2 OUT "^$" ERR "ik-typo.json: joints.1..translaton: not a field here" ARGS ik ${TMP}/ik-typo.json --target 1,1,0)
expect(RC 2 OUT "^$" ERR "--target: item 1: \"nan\" is not a finite number" ARGS ik ${SCENES}/ik/chain10.json --target 1,nan,0)
expect(RC 2 OUT "^$" ERR "--target: expected x,y,z, found 2 numbers" ARGS ik ${SCENES}/ik/chain10.json --target 1,0)
expect(RC 2 OUT "^$" ERR "--target: item 0: .* is out of range .at most 1e6 in size." ARGS ik ${SCENES}/ik/chain10.json --target 1e39,0,0)
expect(RC 2 OUT "^$" ERR "--orientation: expected a non-zero quaternion" ARGS ik ${SCENES}/ik/chain10.json --target 1,0,0 --orientation 0,0,0,0)
expect(RC 2 OUT "^$" ERR "--solver: expected ccd, fabrik" ARGS ik ${SCENES}/ik/chain10.json --target 1,0,0 --solver newton)
expect(RC 2 OUT "^$" ERR "two-bone IK takes exactly 3" ARGS ik ${SCENES}/ik/arm.json --target 1,0,0 --solver two-bone)

# --- motion capture: BVH in kinema sample and kinema convert -----------------------------------
# kinema sample FILE.bvh at the reference's frames agrees with three.js's BVHLoader within 1e-4 of
# the figure's height (and rotations within 1e-4), with both root-offset conventions on the PyMO walk.
if(EXISTS "${SHARED}/bvh/reference.json")
  file(READ "${SHARED}/bvh/reference.json" bvh_ref)
  foreach(entry "cmu_01_01.bvh;samples;added" "pymo_AV_8Walk_Meredith_HVHA_Rep1.bvh;samples;added"
                "pymo_AV_8Walk_Meredith_HVHA_Rep1.bvh;samples_root_position_absolute;ignored")
    list(GET entry 0 bvh)
    list(GET entry 1 key)
    list(GET entry 2 convention)
    string(JSON count LENGTH "${bvh_ref}" files ${bvh} ${key})
    math(EXPR last "${count} - 1")
    set(frames "")
    foreach(i RANGE ${last})
      string(JSON frame MEMBER "${bvh_ref}" files ${bvh} ${key} ${i})
      string(REPLACE "frame_" "" f "${frame}")
      list(APPEND frames "${f}")
    endforeach()
    list(JOIN frames "," frames)
    expect_agrees("${bvh} (root offset ${convention})" ${SHARED}/bvh/reference.json ${TMP}/${bvh}_${convention}.json 1e-4
                  sample ${SHARED}/bvh/${bvh} --frames ${frames} --root-offset ${convention} COMPARE_ARGS ${bvh} ${key})
  endforeach()
  # A capture to glTF (joints as nodes, a stick figure skinned to them, the motion) and back.
  expect(RC 0 ARGS convert ${SHARED}/bvh/cmu_01_01.bvh ${TMP}/walk.glb --scale 0.056444)
  expect(RC 0 OUT "\"name\":\"Hips\"" ARGS sample ${TMP}/walk.glb --at 1)
  expect(RC 0 OUT "\"meshes\":..\"name\":\"stick figure\"" ARGS pose ${TMP}/walk.glb --at 0,1 --every 50)
  expect(RC 0 ARGS convert ${TMP}/walk.glb ${TMP}/walk.bvh --fps 30 --order XYZ)
  expect(RC 0 OUT "\"frames\":688," ARGS sample ${TMP}/walk.bvh --frames 0)
  expect(RC 0 ARGS convert ${SHARED}/bvh/cmu_01_01.bvh ${TMP}/cmu-yxz.bvh --order YXZ)
  # Clean-up on the way: filtered, in place, and cut to a loop.
  expect(RC 0 ERR "loop of frames [0-9]+ to [0-9]+ at 30 frames a second" ARGS convert ${SHARED}/bvh/cmu_01_01.bvh ${TMP}/cmu-loop.bvh --fps 30 --filter 6 --loop 0.8 --loop-max 1.5)
  expect(RC 0 OUT "\"frames\":" ARGS sample ${TMP}/cmu-loop.bvh --frames 0)
  expect(RC 0 ARGS convert ${SHARED}/bvh/cmu_01_01.bvh ${TMP}/cmu-in-place.glb --fps 30 --in-place --scale 0.056444)
  expect(RC 2 ERR "--filter: filter_poses: the cutoff must be above 0 and below half the frame rate" ARGS convert ${SHARED}/bvh/cmu_01_01.bvh ${TMP}/nofilter.bvh --fps 30 --filter 40)
  file(READ ${TMP}/cmu-yxz.bvh head LIMIT 200)
  if(NOT head MATCHES "CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation")
    message(SEND_ERROR "FAILED: kinema convert --order YXZ wrote ${head}")
  endif()
  expect(RC 0 ARGS convert ${SHARED}/gltf/CesiumMan/CesiumMan.gltf ${TMP}/CesiumMan.bvh)
  expect(RC 0 OUT "\"frames\":" ARGS sample ${TMP}/CesiumMan.bvh --fps 10)
endif()
# kinema retarget: CMU 01_01 onto RiggedFigure (its shipped bone map) and onto CesiumMan (a guessed map).
if(EXISTS "${SHARED}/bvh/cmu_01_01.bvh")
  expect(RC 0 ERR "19 bones mapped" ARGS retarget ${SHARED}/bvh/cmu_01_01.bvh ${SHARED}/gltf/RiggedFigure/RiggedFigure.gltf ${TMP}/figure-walk.glb
         --map ${SCENES}/mocap/riggedfigure.bone-map.json)
  expect(RC 0 OUT "\"animation\":\"retargeted\"" ARGS pose ${TMP}/figure-walk.glb --at 0,10 --every 100)
  expect(RC 0 ERR "foot skate 0.06[0-9]* before, [0-9.e-]* after" ARGS retarget ${SHARED}/bvh/cmu_01_01.bvh ${SHARED}/gltf/RiggedFigure/RiggedFigure.gltf
         ${TMP}/figure-clean.glb --map ${SCENES}/mocap/riggedfigure.bone-map.json --fix-feet --filter 8)
  expect(RC 0 OUT "\"animation\":\"retargeted\"" ARGS pose ${TMP}/figure-clean.glb --at 0,10 --every 100)
  expect(RC 0 ERR "19 bones mapped" ARGS retarget ${SHARED}/bvh/cmu_01_01.bvh ${SHARED}/gltf/CesiumMan/CesiumMan.gltf ${TMP}/cesium-walk.glb
         --save-map ${TMP}/cesium.bone-map.json --fps 24)
  file(READ ${TMP}/cesium.bone-map.json cesium_map)
  if(NOT cesium_map MATCHES "\"leftFoot\": \"leg_joint_L_3\"")
    message(SEND_ERROR "FAILED: kinema retarget --save-map wrote ${cesium_map}")
  endif()
  file(WRITE ${TMP}/bad.bone-map.json "{\"format\": \"kinema-bone-map\", \"version\": 1, \"bones\": {\"hips\": \"torso_joint_1\", \"leftFoot\": \"foot_L\"}}")
  expect(RC 2 ERR "bad.bone-map.json: bones: leftFoot: no joint \"foot_L\" in the skeleton"
         ARGS retarget ${SHARED}/bvh/cmu_01_01.bvh ${SHARED}/gltf/RiggedFigure/RiggedFigure.gltf ${TMP}/badmap.glb --map ${TMP}/bad.bone-map.json)
  expect(RC 2 ERR "AnimatedCube.gltf: the file has no skin"
         ARGS retarget ${SHARED}/bvh/cmu_01_01.bvh ${SHARED}/gltf/AnimatedCube/AnimatedCube.gltf ${TMP}/badmap.glb)
  expect(RC 2 ERR "--fps: expected a rate" ARGS retarget ${SHARED}/bvh/cmu_01_01.bvh ${SHARED}/gltf/RiggedFigure/RiggedFigure.gltf ${TMP}/badmap.glb --fps 0)
  expect(RC 2 ERR "--source-map: |no-such.json" ARGS retarget ${SHARED}/bvh/cmu_01_01.bvh ${SHARED}/gltf/RiggedFigure/RiggedFigure.gltf ${TMP}/badmap.glb --source-map no-such.json)
  if(EXISTS ${TMP}/badmap.glb)
    message(SEND_ERROR "FAILED: kinema retarget wrote a file for bad input")
  endif()
endif()
# Bad input: the error names the file, line and column; status 2; nothing on stdout or on disk.
file(WRITE ${TMP}/short.bvh "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n4 5\n")
expect(RC 2 ERR "short.bvh:11:4: frame 1 has 2 numbers; its channels need 3" ARGS sample ${TMP}/short.bvh --frames 0)
expect(RC 2 ERR "short.bvh:11:4: frame 1 has 2 numbers" ARGS convert ${TMP}/short.bvh ${TMP}/short.glb)
file(WRITE ${TMP}/nobrace.bvh "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Wrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1\n")
expect(RC 2 ERR "nobrace.bvh:5:14: CHANNELS: \"Wrotation\" is not a channel" ARGS sample ${TMP}/nobrace.bvh --frames 0)
file(WRITE ${TMP}/ok.bvh "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n4 5 6\n")
expect(RC 0 OUT "\"positions\":\\[\\[1.0,2.0,3.0\\],\\[2.5,3.5,4.5\\]\\]" ARGS sample ${TMP}/ok.bvh --at 0,0.05)
expect(RC 2 ERR "--frames: item 0: expected a frame from 0 to 1" ARGS sample ${TMP}/ok.bvh --frames 2)
expect(RC 2 ERR "--root-offset: expected added" ARGS sample ${TMP}/ok.bvh --frames 0 --root-offset absolute)
expect(RC 2 ERR "--order: expected XYZ" ARGS convert ${TMP}/ok.bvh ${TMP}/ok2.bvh --order XYX)
expect(RC 2 ERR "no-such.bvh" ARGS sample no-such.bvh --frames 0)
if(EXISTS ${TMP}/short.glb OR EXISTS ${TMP}/ok2.bvh OR EXISTS ${TMP}/nofilter.bvh)
  message(SEND_ERROR "FAILED: kinema convert wrote a file for bad input")
endif()

# --- particles: kinema run ---------------------------------------------------------------------
# The lecture's explicit Euler example as a scene: (0.1, 0.2), (0.2, -0.6), (0.3, -2.4).
file(REMOVE_RECURSE ${TMP}/lecture ${TMP}/fountain ${TMP}/bad)
expect(RC 0 OUT "\"frames\":3,.*\"particles\":1" ARGS run ${SCENES}/lecture-euler.json --out ${TMP}/lecture --format csv)
foreach(pair "00000;0.100000001,0.200000003" "00001;0.200000003,-0.600000024" "00002;0.300000012,-2.4000001")
  list(GET pair 0 frame)
  list(GET pair 1 xy)
  file(READ ${TMP}/lecture/frame_${frame}.csv csv)
  if(NOT csv MATCHES "\n${xy},0,")
    message(SEND_ERROR "FAILED: the lecture's Euler step ${frame}: expected ${xy}, found\n${csv}")
  else()
    message(STATUS "ok: the lecture's Euler step ${frame} is ${xy}")
  endif()
endforeach()
expect(RC 0 OUT "\"scene\":\"fountain\",\"frames\":10" ARGS run ${SCENES}/fountain.json --frames 10 --out ${TMP}/fountain)
file(GLOB plys ${TMP}/fountain/*.ply)
list(LENGTH plys count)
file(READ ${TMP}/fountain/frame_00009.ply head LIMIT 60)
if(NOT count EQUAL 10 OR NOT head MATCHES "^ply\nformat binary_little_endian 1.0")
  message(SEND_ERROR "FAILED: kinema run wrote ${count} PLY files, the last beginning ${head}")
endif()
file(WRITE ${TMP}/bad_scene.json "{\"emitters\": [{\"rate\": \"lots\"}]}")
expect(RC 2 ERR "bad_scene.json: emitters\\[0\\].rate: expected a number, found \"lots\"" ARGS run ${TMP}/bad_scene.json --out ${TMP}/bad)
if(EXISTS ${TMP}/bad)
  message(SEND_ERROR "FAILED: a bad scene created its output folder")
endif()
file(WRITE ${TMP}/boom.json "{\"forces\": {\"gravity\": [0, 1e30, 0]}, \"emitters\": [{\"bursts\": [{\"time\": 0, \"count\": 2}]}]}")
expect(RC 3 ERR "step 1 .*particle 0 blew up" ARGS run ${TMP}/boom.json)
expect(RC 2 ERR "--format: expected ply or csv" ARGS run ${SCENES}/fountain.json --format vtk)
# Fireworks on two threads: the sub-emitters' sparks outnumber the rockets by far.
expect(RC 0 OUT "\"scene\":\"fireworks\",\"frames\":120,.*\"maxParticles\":[0-9][0-9][0-9]+" ARGS run ${SCENES}/fireworks.json --frames 120 --threads 2)
expect(RC 2 ERR "--threads: expected 0" ARGS run ${SCENES}/fountain.json --threads 999)
# A mesh collider read from an OBJ file beside the scene, and a missing one named with its path.
file(WRITE ${TMP}/wall.obj "v 1 -5 -5\nv 1 5 -5\nv 1 5 5\nv 1 -5 5\nf 1 2 3 4\n")
file(WRITE ${TMP}/walled.json "{\"forces\": {\"gravity\": [0, 0, 0]}, \"frames\": 5, \"emitters\": [{\"direction\": [1, 0, 0], \"speed\": 300, \"bursts\": [{\"time\": 0, \"count\": 4}]}], \"colliders\": [{\"shape\": \"mesh\", \"mesh\": {\"obj\": \"wall.obj\"}}]}")
file(REMOVE_RECURSE ${TMP}/walled)
expect(RC 0 OUT "\"frames\":5,.*\"particles\":4" ARGS run ${TMP}/walled.json --out ${TMP}/walled --format csv)
file(READ ${TMP}/walled/frame_00004.csv walled)
if(walled MATCHES "\n(1[.][0-9]*[1-9]|[2-9][0-9.]*|[0-9][0-9]+[0-9.]*),")
  message(SEND_ERROR "FAILED: a particle passed the OBJ wall at x = 1:\n${walled}")
endif()
file(WRITE ${TMP}/unwalled.json "{\"colliders\": [{\"shape\": \"mesh\", \"mesh\": {\"obj\": \"nowhere.obj\"}}]}")
expect(RC 2 ERR "unwalled.json: colliders\\[0\\].mesh.obj: .*nowhere.obj: cannot open the file" ARGS run ${TMP}/unwalled.json)
# --- fluids: kinema run ------------------------------------------------------------------------
# Every shipped fluid scene runs (a few frames) and keeps its fluid in its tank; the dam break
# writes binary PLY with density and pressure, and legacy VTK for ParaView.
file(REMOVE_RECURSE ${TMP}/dam ${TMP}/damvtk ${TMP}/badfluid)
expect(RC 0 OUT "\"scene\":\"dam-break\",\"frames\":3,.*\"particles\":8000,\"leftOut\":0,\"solver\":\"dfsph\".*\"meanDivergenceIterations\":[1-9]"
       ARGS run ${SCENES}/fluid-dam-break.json --frames 3 --out ${TMP}/dam)
file(READ ${TMP}/dam/frame_00002.ply head LIMIT 320)
if(NOT head MATCHES "^ply\nformat binary_little_endian 1.0\n.*element vertex 8000\n.*property float density\nproperty float pressure\nend_header\n")
  message(SEND_ERROR "FAILED: the fluid's PLY frame begins ${head}")
endif()
file(SIZE ${TMP}/dam/frame_00002.ply size)
if(size LESS 256000 OR size GREATER 256400)
  message(SEND_ERROR "FAILED: the fluid's PLY frame is ${size} bytes, expected the header and 8000 x 32 bytes")
endif()
expect(RC 0 OUT "\"format\":\"vtk\"" ARGS run ${SCENES}/fluid-dam-break.json --frames 1 --out ${TMP}/damvtk --format vtk)
file(READ ${TMP}/damvtk/frame_00000.vtk vtk LIMIT 120)
if(NOT vtk MATCHES "^# vtk DataFile Version 3.0\nKinema SPH fluid [(]SI units[)]\nBINARY\nDATASET POLYDATA\nPOINTS 8000 float\n")
  message(SEND_ERROR "FAILED: the fluid's VTK frame begins ${vtk}")
endif()
foreach(scene fluid-double-dam-break fluid-drop-into-pool fluid-pour-over-obstacle)
  expect(RC 0 OUT "\"frames\":2,.*\"leftOut\":0" ARGS run ${SCENES}/${scene}.json --frames 2)
endforeach()
expect(RC 2 ERR "--format: expected ply or vtk for a fluid scene" ARGS run ${SCENES}/fluid-dam-break.json --format csv)
file(WRITE ${TMP}/bad_fluid.json "{\"format\": \"kinema-fluid\", \"version\": 1, \"fluid\": {\"particleRadius\": \"small\"}, \"blocks\": [{\"min\": [0,0,0], \"max\": [1,1,1]}]}")
expect(RC 2 ERR "bad_fluid.json: fluid.particleRadius: expected a number, found \"small\"" ARGS run ${TMP}/bad_fluid.json --out ${TMP}/badfluid)
if(EXISTS ${TMP}/badfluid)
  message(SEND_ERROR "FAILED: a bad fluid scene created its output folder")
endif()
file(WRITE ${TMP}/huge_fluid.json "{\"format\": \"kinema-fluid\", \"version\": 1, \"fluid\": {\"particleRadius\": 5}, \"blocks\": [{\"min\": [0,0,0], \"max\": [1,1,1]}]}")
expect(RC 2 ERR "huge_fluid.json: fluid: particleRadius: expected 1e-4 .. 1 m, found 5" ARGS run ${TMP}/huge_fluid.json)
file(WRITE ${TMP}/typo_fluid.json "{\"format\": \"kinema-fluid\", \"version\": 1, \"boundaries\": [{\"box\": {\"min\": [0,0,0], \"max\": [1,1,1]}, \"contianer\": true}], \"blocks\": []}")
expect(RC 2 ERR "typo_fluid.json: boundaries\\[0\\].contianer: not a field here" ARGS run ${TMP}/typo_fluid.json)
file(WRITE ${TMP}/lost_mesh.json "{\"format\": \"kinema-fluid\", \"version\": 1, \"boundaries\": [{\"mesh\": {\"ply\": \"nowhere.ply\"}}], \"blocks\": [{\"min\": [0,0,0], \"max\": [0.1,0.1,0.1]}]}")
expect(RC 2 ERR "lost_mesh.json: boundaries\\[0\\].mesh.ply: .*nowhere.ply: cannot open the file" ARGS run ${TMP}/lost_mesh.json)
# A blow-up stops with the step and the particle (a limit of 1 cm/s that gravity passes at once).
file(WRITE ${TMP}/fast_fluid.json "{\"format\": \"kinema-fluid\", \"version\": 1, \"fluid\": {\"particleRadius\": 0.01, \"maxSpeed\": 0.01}, \"blocks\": [{\"min\": [0,0,0], \"max\": [0.1,0.1,0.1]}]}")
expect(RC 3 ERR "fast_fluid.json: frame 0: the fluid blew up at step 1 .*particle [0-9]+ at" ARGS run ${TMP}/fast_fluid.json)

# --- surfaces: kinema mesh ---------------------------------------------------------------------
# A frame of the dam break (8000 particles, a 0.1 x 0.2 x 0.05 m column of water at rest) meshed: its
# volume is the column's, 1e-3 m^3, within 5% (the fields round its edges); OBJ text and binary PLY.
file(REMOVE ${TMP}/surface.obj ${TMP}/surface.ply ${TMP}/nosurface.obj)
expect(RC 0 OUT "\"particles\":8000,.*\"triangles\":[1-9][0-9]*,.*\"volume\":0\\.(0009[5-9]|0010[0-4])"
       ARGS mesh ${TMP}/dam/frame_00000.ply --radius 0.0025 --out ${TMP}/surface.obj)
file(READ ${TMP}/surface.obj obj LIMIT 80)
if(NOT obj MATCHES "^# Kinema surface: [0-9]+ vertices, [0-9]+ triangles\nv ")
  message(SEND_ERROR "FAILED: the surface OBJ begins ${obj}")
endif()
expect(RC 0 OUT "\"field\":\"colour\",.*\"volume\":0\\.(0009[5-9]|0010[0-4])"
       ARGS mesh ${TMP}/dam/frame_00000.ply --radius 0.0025 --field colour --threads 2 --out ${TMP}/surface.ply)
file(READ ${TMP}/surface.ply ply LIMIT 100)
if(NOT ply MATCHES "^ply\nformat binary_little_endian 1.0\ncomment Kinema surface\nelement vertex [0-9]+\n")
  message(SEND_ERROR "FAILED: the surface PLY begins ${ply}")
endif()
expect(RC 2 ERR "kinema mesh: ${TMP}/nowhere.ply: cannot open the file" ARGS mesh ${TMP}/nowhere.ply --radius 0.0025 --out ${TMP}/nosurface.obj)
expect(RC 2 ERR "particle_radius must be positive" ARGS mesh ${TMP}/dam/frame_00000.ply --radius -1 --out ${TMP}/nosurface.obj)
expect(RC 0 OUT "\"triangles\":[1-9]" ARGS mesh ${TMP}/dam/frame_00000.ply --radius 0.0025 --smooth 5 --out ${TMP}/surface.obj)
expect(RC 2 ERR "--smooth: expected 0 .. 100 iterations" ARGS mesh ${TMP}/dam/frame_00000.ply --radius 0.0025 --smooth 101 --out ${TMP}/nosurface.obj)
# Yu and Turk's anisotropic kernels keep the column's volume (5%) by default; moving the kernels'
# centres half way to their neighbours' mean shrinks it (measured 0.82e-3 m^3).
expect(RC 0 OUT "\"field\":\"anisotropic\",.*\"volume\":0\.(0009[5-9]|0010[0-4])"
       ARGS mesh ${TMP}/dam/frame_00000.ply --radius 0.0025 --field anisotropic --out ${TMP}/surface.ply)
expect(RC 0 OUT "\"field\":\"anisotropic\",.*\"volume\":0\.000(7[5-9]|8[0-9])"
       ARGS mesh ${TMP}/dam/frame_00000.ply --radius 0.0025 --field anisotropic --anisotropic-smoothing 0.5 --out ${TMP}/surface.ply)
expect(RC 2 ERR "--anisotropic-smoothing: expected 0 .. 1" ARGS mesh ${TMP}/dam/frame_00000.ply --radius 0.0025 --field anisotropic --anisotropic-smoothing 2 --out ${TMP}/nosurface.obj)
expect(RC 2 ERR "--field: expected zhu-bridson, colour or anisotropic, found \"smooth\"" ARGS mesh ${TMP}/dam/frame_00000.ply --radius 0.0025 --field smooth --out ${TMP}/nosurface.obj)
expect(RC 2 ERR "--out: .*nosurface.stl: expected a .obj or .ply file name" ARGS mesh ${TMP}/dam/frame_00000.ply --radius 0.0025 --out ${TMP}/nosurface.stl)
file(WRITE ${TMP}/nan_points.ply "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n0 nan 0\n")
expect(RC 2 ERR "nan_points.ply: .*vertex 1" ARGS mesh ${TMP}/nan_points.ply --radius 0.0025 --out ${TMP}/nosurface.obj)
if(EXISTS ${TMP}/nosurface.obj OR EXISTS ${TMP}/nosurface.stl)
  message(SEND_ERROR "FAILED: kinema mesh wrote a file for bad input")
endif()
# The dam break's scene asks for its surface: kinema run wrote one mesh per frame beside the frames.
foreach(f 0 1 2)
  if(NOT EXISTS ${TMP}/dam/surface_0000${f}.ply)
    message(SEND_ERROR "FAILED: kinema run wrote no surface_0000${f}.ply")
  endif()
endforeach()
file(READ ${TMP}/dam/surface_00002.ply ply LIMIT 100)
if(NOT ply MATCHES "^ply\nformat binary_little_endian 1.0\ncomment Kinema surface\nelement vertex [1-9][0-9]*\n")
  message(SEND_ERROR "FAILED: the run's surface PLY begins ${ply}")
endif()
file(REMOVE_RECURSE ${TMP}/badsurface)
file(WRITE ${TMP}/bad_surface.json "{\"format\": \"kinema-fluid\", \"version\": 1, \"surface\": {\"voxel\": \"big\"}, \"blocks\": [{\"min\": [0,0,0], \"max\": [0.1,0.1,0.1]}]}")
expect(RC 2 ERR "bad_surface.json: surface.voxel: expected a number" ARGS run ${TMP}/bad_surface.json --out ${TMP}/badsurface)
file(WRITE ${TMP}/typo_surface.json "{\"format\": \"kinema-fluid\", \"version\": 1, \"surface\": {\"feild\": \"colour\"}, \"blocks\": [{\"min\": [0,0,0], \"max\": [0.1,0.1,0.1]}]}")
expect(RC 2 ERR "typo_surface.json: surface.feild: not a field here" ARGS run ${TMP}/typo_surface.json --out ${TMP}/badsurface)
if(EXISTS ${TMP}/badsurface)
  message(SEND_ERROR "FAILED: a scene with a bad surface created its output folder")
endif()
