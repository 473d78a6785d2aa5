# ctest -P script: merges the images' figures (written by roam-target-check) into
# build/target/report.json, adds the Q16.16 / M4F float cost ratios (M3 and M0), and checks the
# targets (README, "On the target"). A met target is asserted as it stands; a missed one is
# listed in "targets_missed" and held to what is measured now (a small margin above) so that it
# can only get better — the bounds are in the `limit` calls below.
# The -Os variants of the three images (m3_q16_os, m0_q16_os, m4f_float_os) are reported beside
# them: text and instruction counts, with the same stack bound and the same text targets; their
# ratios to the M4F (-O2) are reported, not asserted.
#   -DOUT_DIR -DIMAGES=m4f_float,m3_q16,m0_q16,m3_q16_os,m0_q16_os,m4f_float_os
cmake_policy(VERSION 3.25)
string(REPLACE "," ";" IMAGES "${IMAGES}")
set(report "{\"images\": {}}")
foreach(image IN LISTS IMAGES)
  file(READ "${OUT_DIR}/${image}.json" figures)
  string(JSON report SET "${report}" images ${image} "${figures}")
endforeach()
set(failures "")
set(missed "")
set(met "")
# limit(WHAT VALUE TARGET HOLD): VALUE ≤ TARGET is the target; above it, a miss, and a failure
# beyond HOLD (= TARGET once the target is met). Values are integers (ratios in hundredths).
function(limit what value target hold)
  if(value GREATER target)
    set(missed ${missed} "${what}: ${value} (target <= ${target})" PARENT_SCOPE)
    if(value GREATER hold)
      set(failures ${failures} "${what}: ${value} (held to <= ${hold} until the target is met)" PARENT_SCOPE)
    endif()
  else()
    set(met ${met} "${what}: ${value} <= ${target}" PARENT_SCOPE)
  endif()
endfunction()

foreach(image IN LISTS IMAGES)
  foreach(w ellipse_roam learned learned_two_obstacles arm_step)
    string(JSON stack GET "${report}" images ${image} evaluation ${w} stack_bytes_max)
    limit("${image} ${w} stack bytes" ${stack} 2048 2048)
  endforeach()
endforeach()
# The M4F float figures: no regression (4,648 and 1,056 measured; the first targets were 20,000
# and 2,000 — the 4,648 is 4,392 + what the one-scale Angle model costs: 4 clusters of ~26
# support vectors instead of 6 of ~22, the model and not the code changed), the learned model
# alone ≤ 2,500 (met: 2,147), and the arm cycle's 8,000, missed then (10,580). The continuous learned
# field (face bands and the blended speed, docs/algorithm.md §6.10) cost ~5%: learned + two
# obstacles 4,648 → 4,906, the learned model alone 2,147 → 2,403. roam's own float sin, cos,
# atan2, exp, log, pow (roam/float_math.hpp) instead of newlib's won more back: learned + two
# obstacles 4,904 → 4,335 (met again), one ellipse 1,050 → 882, arm cycle 10,814 → 9,237; the
# fuzz finding's guard against denormal normals (math::normalizing_unit) 4,384, 904, 9,283; the
# link check's cached bounds, out of line, arm cycle 9,022; one forward kinematics per cycle
# 8,612; 2D ROAM's rotations summed as angles from f (two obstacles 4,334 → 3,956) 8,250; the
# look-ahead link check asking only whether a link would touch (link_clearance_or_bound: pairs
# whose bound is ≥ 0 not sampled) 7,661 — the 8,000 met, asserted; the learned sample's speed and
# directions taken as they are by ROAM 7,662 (learned + two obstacles 3,950, one ellipse 917).
string(JSON m4f_obstacles GET "${report}" images m4f_float evaluation learned_two_obstacles instructions_mean)
string(JSON m4f_ellipse GET "${report}" images m4f_float evaluation ellipse_roam instructions_mean)
string(JSON m4f_arm GET "${report}" images m4f_float evaluation arm_step instructions_mean)
limit("M4F float learned + two obstacles instructions" ${m4f_obstacles} 4750 4750)
limit("M4F float one ellipse instructions" ${m4f_ellipse} 1100 1100)
string(JSON m4f_learned GET "${report}" images m4f_float evaluation learned instructions_mean)
limit("M4F float learned model alone instructions" ${m4f_learned} 2500 2500)
limit("M4F float arm cycle instructions" ${m4f_arm} 8000 8000)

# Q16.16 against the M4F float, per workload: M3 ≤ 3×, M0 ≤ 5× (hundredths).
# Held about 2% above the measured ratio (M3 / M0, hundredths of the M4F's count). Since the
# fixed-point RBF sum, the table-and-polynomial atan2 and math::divide (this order): M3 learned
# 5.40x -> 4.39x -> 4.11x -> 4.12x, with two obstacles 5.15x -> 4.65x -> 4.11x -> 4.14x; the M0's
# atan2 costs twice the CORDIC's (two divisions without a divide instruction), the shared
# reciprocal of math::divide wins part of it back. Then the M4F got faster (its own float math,
# above) with the Q16.16 counts unchanged: M3 4.14x -> 4.67x with two obstacles, 5.35x -> 6.37x
# one ellipse, 6.05x -> 7.08x the arm cycle; the link check's cached bounds took the arm cycle
# to 6.31x (M3) and 25.3x (M0). Then + and − by the overflow flag, the M3's root and
# short-cut divisions from UDIV, constants for π/2, 1/3, 1/1024 and 1/8 (no division at run
# time) and sin and cos from one call: M3 6.21x -> 5.14x one ellipse, 4.16x -> 3.42x learned,
# 4.62x -> 3.82x with two obstacles, 6.31x -> 4.38x the arm cycle; M0 25.6x / 17.1x / 19.2x /
# 25.3x -> 23.4x / 15.9x / 17.6x / 21.6x. Then the learned model's own evaluation (the RBF
# kernel rounded from its upper word, one scale: no renormalized world direction, faces behind
# the ray skipped, the fade's root only near the attractor): M3 learned 2.99x — the 3x target
# met, asserted — with two obstacles 3.61x, the arm cycle 4.27x; M0 13.9x / 16.8x / 21.4x.
# Then the wall direction (the learned field continuous across walls where it can be): it runs
# in the wall bands only, but there a root and two divisions more per wall, which the M0 pays
# most for: M0 with two obstacles 16.8x -> 17.2x, the arm cycle 21.4x -> 21.8x (held there);
# and one capacity for both of the firmware's scenes (one avoider instance, 0.9-1.4 KiB less
# text), which takes the M4F's one ellipse from 912 to 942 instructions (the capacity-2 loops).
# Then one forward kinematics per arm cycle instead of three (chain_frames): the arm cycle M4F
# 8,956 -> 8,612, M3 38,510 -> 37,250, M0 195,500 -> 189,231; as ratios M3 4.30x -> 4.33x and M0
# 21.8x -> 22.0x, because the M4F saved a larger share. The M3's -O2 text grew by 1 KiB (its
# harness inlines the frames' copies differently); every -Os image stayed within 60 B.
# Then fewer divisions and transcendentals (docs/fixed_point_speedups.md, "Sixth round"):
# divisions whose result is known skipped, 2D ROAM's rotations summed as angles from f, unit
# vectors by one reciprocal, atan2 from one division: M3 5.05x -> 4.11x one ellipse, 2.99x ->
# 2.87x learned, 3.63x -> 3.36x with two obstacles, 4.33x -> 4.22x the arm cycle; M0 23.8x /
# 14.0x / 17.2x / 22.0x -> 19.0x / 13.5x / 15.8x / 21.4x (the M4F gained 4-9% of its own on the
# workloads with obstacles).
# Then the look-ahead link check by its sign (the arm cycle M4F 8,250 -> 7,661, M3 34,876 ->
# 31,111, M0 176,854 -> 157,531): M3 4.22x -> 4.06x, M0 21.4x -> 20.6x. Then ROAM from the
# learned sample's speed and directions (no norms and unit vectors of its products): M3 with two
# obstacles 3.36x -> 3.17x, the arm cycle 4.06x -> 3.96x; M0 15.8x -> 14.8x, 20.6x -> 20.0x.
# Then the rotation weight's 1/Γ only where it is the answer: M3 4.11x -> 4.03x one ellipse,
# 3.17x -> 3.13x with two obstacles, 3.96x -> 3.94x the arm cycle; M0 18.9x -> 18.6x, 14.8x ->
# 14.7x, but its arm cycle 20.0x -> 20.3x (GCC's inlining on ARMv6-M moved).
# Then short vectors doubled by one shift instead of a loop (ninth round): M3 4.03x -> 3.92x,
# 2.87x -> 2.85x, 3.13x -> 3.11x, 3.94x -> 3.93x; M0 18.6x -> 18.2x, 13.5x -> 13.4x, 14.7x ->
# 14.5x, 20.3x -> 19.9x; the M4F unchanged.
set(hold_m3_ellipse_roam 400)  # 3.92x
set(hold_m3_learned 300)  # met: 2.85x
set(hold_m3_learned_two_obstacles 316)  # 3.10x
set(hold_m3_arm_step 400)  # 3.92x
set(hold_m0_ellipse_roam 1851)  # 18.15x
set(hold_m0_learned 1367)  # 13.40x
set(hold_m0_learned_two_obstacles 1478)  # 14.49x
set(hold_m0_arm_step 2028)  # 19.88x
foreach(w ellipse_roam learned learned_two_obstacles arm_step)
  set(hold_m3_os_${w} 100000)  # reported only
  set(hold_m0_os_${w} 100000)
endforeach()
foreach(spec "m3_q16;m3;300" "m0_q16;m0;500" "m3_q16_os;m3_os;300" "m0_q16_os;m0_os;500")
  list(GET spec 0 image)
  list(GET spec 1 tag)
  list(GET spec 2 target)
  if(NOT image IN_LIST IMAGES)
    continue()
  endif()
  set(ratios "{}")
  foreach(w ellipse_roam learned learned_two_obstacles arm_step)
    string(JSON a GET "${report}" images ${image} evaluation ${w} instructions_mean)
    string(JSON b GET "${report}" images m4f_float evaluation ${w} instructions_mean)
    math(EXPR ratio_x100 "(${a} * 100) / ${b}")
    math(EXPR whole "${ratio_x100} / 100")
    math(EXPR frac "${ratio_x100} % 100")
    if(frac LESS 10)
      set(frac "0${frac}")
    endif()
    string(JSON ratios SET "${ratios}" ${w} "${whole}.${frac}")
    limit("${image} ${w} / M4F float instructions (x100)" ${ratio_x100} ${target} ${hold_${tag}_${w}})
  endforeach()
  string(JSON report SET "${report}" ${image}_over_m4f_float "${ratios}")
endforeach()

# Image text: M3 and M0 ≤ 32 KiB, M4F ≤ 28 KiB (the whole image: core, model, two scenes, the
# arm and the measuring harness, which divides 64-bit numbers by shift and subtract instead of
# linking the C library's __aeabi_uldivmod: board/divide.hpp). Met at -Os on all three (the
# M4F's since core stopped linking newlib's float libm, ~8.8 KiB of it).
set(text_target_m3_q16_os 32768)
set(text_target_m0_q16_os 32768)
set(text_target_m4f_float 28672)
set(text_target_m4f_float_os 28672)
set(text_target_m3_q16 32768)
set(text_target_m0_q16 32768)
set(text_hold_m4f_float 47300)  # 47,196 B measured (45,416 before 2D ROAM's angle sum)
set(text_hold_m4f_float_os 28672)  # met: 28,304 B
set(text_hold_m3_q16 54100)  # 53,700 B (51,868 before the shared frames)
set(text_hold_m0_q16 59900)  # 58,956 B (57,828 before GCC inlined the Q30 multiply into exp_q30,
                                # with ROAM taking the learned speed and directions; -O2 has no target)
set(text_hold_m3_q16_os 32768)  # met: 31,776 B (30,168 before the atan2 table and the reciprocal unit)
set(text_hold_m0_q16_os 32768)  # met: 32,508 B
foreach(image IN LISTS IMAGES)
  string(JSON text GET "${report}" images ${image} size text)
  limit("${image} text bytes" ${text} ${text_target_${image}} ${text_hold_${image}})
endforeach()

set(missed_json "[]")
foreach(m IN LISTS missed)
  string(JSON len LENGTH "${missed_json}")
  string(JSON missed_json SET "${missed_json}" ${len} "\"${m}\"")
endforeach()
string(JSON report SET "${report}" targets_missed "${missed_json}")
foreach(m IN LISTS met)
  message(STATUS "target met: ${m}")
endforeach()
foreach(m IN LISTS missed)
  message(STATUS "target not met: ${m}")
endforeach()
list(LENGTH failures failure_count)
file(WRITE "${OUT_DIR}/report.json" "${report}\n")
message(STATUS "wrote ${OUT_DIR}/report.json")
if(failure_count GREATER 0)
  string(REPLACE ";" "\n  " text "${failures}")
  message(FATAL_ERROR "bounds exceeded:\n  ${text}")
endif()
