# CMake toolchain: Debian 12 cross compiler g++-aarch64-linux-gnu + Debian multiarch arm64 -dev packages
# (dpkg --add-architecture arm64; apt-get install g++-aarch64-linux-gnu qemu-user libtinygltf-dev:arm64).
#
# Where things live on Debian multiarch:
#   /usr/aarch64-linux-gnu/{lib,include}   cross libc + libstdc++ (libc6-dev-arm64-cross, ...)
#   /usr/lib/aarch64-linux-gnu             arm64 packages' libs and CMake configs (libtinygltf-dev:arm64 etc.)
#   /usr/include, /usr/share/cmake         arch-independent headers / configs (glm, nlohmann-json, stb, tiny_gltf.h)
# so "/" must be a find root too: with only /usr/aarch64-linux-gnu, find_package(glm/TinyGLTF) fails.
# CMAKE_LIBRARY_ARCHITECTURE makes find_* look in <prefix>/lib/aarch64-linux-gnu (never x86_64-linux-gnu).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(CMAKE_C_COMPILER   aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)   # build tools (cmake, python, ...) are host programs
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config: read only arm64 .pc files (+ arch-independent ones), never the amd64 ones.
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "")

# try_run / add_test / custom commands on built targets run through qemu-user.
# NOT "-L /usr/aarch64-linux-gnu": that picks the cross loader (libc6-arm64-cross 2.36-8cross1) while
# the host /etc/ld.so.cache (which libc6:arm64 fills) then resolves libc.so.6 to libc6:arm64's
# 2.36-9+deb12uN in /lib/aarch64-linux-gnu -> mismatched ld.so/libc, pthread_create hangs forever.
# libc6:arm64 (pulled in by libtinygltf-dev:arm64) provides /lib/ld-linux-aarch64.so.1 itself,
# so no prefix is needed and loader, libc, libstdc++ and libtinygltf all come from multiarch.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64)
