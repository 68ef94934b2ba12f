# Cross toolchain for a Cortex-M4F ECU (single-precision FPU, hard-float ABI) with
# Debian's gcc-arm-none-eabi and libnewlib-arm-none-eabi (newlib-nano).
#
#   cmake -S examples/ecu_m4f -B build-ecu -G Ninja \
#         -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-none-eabi-cortex-m4f.cmake
#
# Floating point: -ffp-contract=off. The FPv4 unit has a fused multiply-add (VFMA),
# which GCC would otherwise use for a*b + c; the host build (x86-64 without FMA, and
# ehctl's own CMakeLists sets -ffp-contract=off as well) rounds the product first.
# With contraction off on both sides every float operation rounds the same way, and
# the firmware computes the host's float controller bit for bit.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
find_program(CMAKE_SIZE arm-none-eabi-size)
find_program(CMAKE_NM arm-none-eabi-nm)
find_program(CMAKE_OBJDUMP arm-none-eabi-objdump)
# No host executables can run: let try_compile build a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(EHCTL_M4F_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
# -fsingle-precision-constant is not used: it would also change host-visible constant
# folding (T(1e-3) is already float in the library); -Wdouble-promotion catches
# accidental double arithmetic instead.
set(EHCTL_M4F_COMMON_FLAGS
    "${EHCTL_M4F_CPU_FLAGS} -ffp-contract=off -ffunction-sections -fdata-sections -Wdouble-promotion")
set(CMAKE_C_FLAGS_INIT "${EHCTL_M4F_COMMON_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT
    "${EHCTL_M4F_COMMON_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${EHCTL_M4F_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "${EHCTL_M4F_CPU_FLAGS} --specs=nano.specs -nostartfiles -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
