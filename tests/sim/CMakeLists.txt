# Harness tests: plants against closed forms; the harness with the probe image in simavr; the CLI.
add_executable(sim_tests test_plants.cpp test_harness.cpp test_pssim_cli.cpp test_bootloader.cpp test_devices.cpp
                         test_lcd.cpp test_lcd_cli.cpp test_heater_cli.cpp
                         test_boot_random_frames.cpp)
target_link_libraries(sim_tests PRIVATE pssim GTest::gtest_main)
target_include_directories(sim_tests PRIVATE ../support ${CMAKE_SOURCE_DIR}/bootloader)  # boot_format.h
target_compile_definitions(sim_tests PRIVATE PROBE_ELF="${FW_OUTPUT_DIR}/harness_probe.elf"
                                             PROBE_HEX="${FW_OUTPUT_DIR}/harness_probe.hex"
                                             LCD_PROBE_ELF="${FW_OUTPUT_DIR}/lcd_probe.elf"
                                             PSSIM_BIN="$<TARGET_FILE:pssim_cli>"
                                             BOOT_M88_HEX="${FW_OUTPUT_DIR}/psboot-atmega88.hex"
                                             BOOT_M168_HEX="${FW_OUTPUT_DIR}/psboot-atmega168.hex"
                                             BOOT_HEX="${FW_OUTPUT_DIR}/psboot.hex"
                                             APP_HEX="${FW_OUTPUT_DIR}/pscontrol.hex"
                                             APP_M168_HEX="${FW_OUTPUT_DIR}/pscontrol-atmega168.hex"
                                             APP_TEST_HEX="${FW_OUTPUT_DIR}/pscontrol_test.hex"
                                             FW_DIR="${FW_OUTPUT_DIR}"
                                             PSC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")  # docs/panel.md, scenarios
add_dependencies(sim_tests avr_images avr_app_images pssim_cli)
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 30)

# The application images' ELF files carry their stamped descriptor (psstamp recomputes it); the .hex
# files are checked by Bootloader.ImagesCarryAStampedDescriptor.
add_test(NAME psstamp_check_application_images
  COMMAND sh -c "$0 --check $1 && $0 --check $2" $<TARGET_FILE:psstamp> ${FW_OUTPUT_DIR}/pscontrol.elf
          ${FW_OUTPUT_DIR}/pscontrol_test.elf)

# ... and psstamp's check sees a changed byte, and stamping again repairs it (the byte at file offset 0x400
# lies in .text, which starts at offset 0x94)
add_test(NAME psstamp_check_sees_a_changed_byte
  COMMAND sh -c "set -e; t=$(mktemp); trap 'rm -f $t' EXIT; cp $1 $t
                 printf '\\125' | dd of=$t bs=1 seek=1024 conv=notrunc 2>/dev/null
                 if $0 --check $t; then echo 'FAIL: not seen'; exit 1; fi
                 $0 $t; $0 --check $t" $<TARGET_FILE:psstamp> ${FW_OUTPUT_DIR}/pscontrol.elf)

# A real client on the pseudo-terminal: socat talks to pssim --pty.
find_program(SOCAT socat REQUIRED)
add_test(NAME pty_roundtrip_with_socat
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pty_roundtrip.sh $<TARGET_FILE:pssim_cli> ${FW_OUTPUT_DIR}/harness_probe.elf)
set_tests_properties(pty_roundtrip_with_socat PROPERTIES TIMEOUT 60)

# The real avrdude (Debian's) against psboot in pssim over the pty, in real time (tests/sim/avrdude_upload.sh).
find_program(AVRDUDE avrdude REQUIRED)
foreach(_case fresh running interrupted bootsection truncated holed)
  add_test(NAME avrdude_upload_${_case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/avrdude_upload.sh ${_case} $<TARGET_FILE:pssim_cli>
            ${FW_OUTPUT_DIR}/psboot.hex ${FW_OUTPUT_DIR}/pscontrol.hex)
  set_tests_properties(avrdude_upload_${_case} PROPERTIES TIMEOUT 150)
endforeach()
# ... and an upload of each larger device's own image with its own psboot, -p m168 / -p m328p (the fresh case:
# upload, verify, the closed loop, EEPROM, on the device's pssim core)
foreach(_mcu atmega168 atmega328p)
  add_test(NAME avrdude_upload_${_mcu}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/avrdude_upload.sh fresh $<TARGET_FILE:pssim_cli>
            ${FW_OUTPUT_DIR}/psboot-${_mcu}.hex ${FW_OUTPUT_DIR}/pscontrol-${_mcu}.hex ${_mcu})
  set_tests_properties(avrdude_upload_${_mcu} PROPERTIES TIMEOUT 150)
endforeach()
# Upload time in simulated seconds (./run bench).
add_executable(bench_upload bench_upload.cpp)
target_link_libraries(bench_upload PRIVATE pssim)
target_include_directories(bench_upload PRIVATE ../support)
target_compile_definitions(bench_upload PRIVATE BOOT_HEX="${FW_OUTPUT_DIR}/psboot.hex" APP_HEX="${FW_OUTPUT_DIR}/pscontrol.hex")
add_dependencies(bench_upload avr_images)

# psctl against the simulated board over the pty (tests/sim/psctl_session.sh).
foreach(_case params refusals tune-rc tune-fopdt image link chatter restore interrupt exclusive manual flash-check)
  add_test(NAME psctl_${_case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/psctl_session.sh ${_case} $<TARGET_FILE:psctl> $<TARGET_FILE:pssim_cli>
            ${FW_OUTPUT_DIR}/pscontrol.hex ${FW_OUTPUT_DIR}/psboot.hex)
  set_tests_properties(psctl_${_case} PROPERTIES TIMEOUT 200)
endforeach()

# Bengtsson's heating-plant identification as a user would do it: psctl step 1 -> 3 V, psctl tune --model
# fopdt --ts 4.4 gives K, L, T within 5 %; the printed firmware commands taken or refused as tune says
# (tools/psstudy/identify_heater.sh; about 25 s at --speed 40).
add_test(NAME psctl_identify_heater
  COMMAND bash ${PROJECT_SOURCE_DIR}/tools/psstudy/identify_heater.sh $<TARGET_FILE:psctl> $<TARGET_FILE:pssim_cli>
          ${FW_OUTPUT_DIR}/pscontrol.hex ${CMAKE_BINARY_DIR}/study-ctest)
set_tests_properties(psctl_identify_heater PROPERTIES TIMEOUT 120 FIXTURES_SETUP heater_identified)
# The heating study's reduced version (docs/heating.md): the six laws through the three 17-minute tests
# on the paper's plant, from that identification; every run completes and settles into a bounded regime,
# and a repeated run's trace is byte-identical. Not which law wins.
add_test(NAME study_heating_reduced
  COMMAND bash ${PROJECT_SOURCE_DIR}/tools/psstudy/study_heating.sh $<TARGET_FILE_DIR:psctl> ${FW_OUTPUT_DIR}
          ${CMAKE_BINARY_DIR}/study-ctest --reduced --reuse-identification)
set_tests_properties(study_heating_reduced PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED heater_identified)

# One simulated hour of pssoak (./run soak runs 24): random commands, bytes, saves, power cuts, invariants
# checked (docs/testing.md). About 11 s of CPU (more under ASan).
add_test(NAME soak_one_hour COMMAND pssoak --hours 1 --seed 1)
set_tests_properties(soak_one_hour PROPERTIES LABELS soak TIMEOUT 600)
