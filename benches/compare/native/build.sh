#!/bin/bash
# Builds the peers' own loops into $BUILD (default target/peers) against the
# libraries that `pip install mujoco pin` ship, found through the Python of
# that environment ($PY, default python3): bench_mj (C, mj_forward), and
# bench_pin / bench_pin_chain (C++, Pinocchio's aba instantiated inside the
# wheel's libpinocchio_default.so: the code its Python binding runs), and
# bench_pin_robot (a URDF robot: aba, rnea, crba, computeABADerivatives).
# Needs Debian's libeigen3-dev, liburdfdom-headers-dev and pkg-config. The three sources are the
# team's measuring tools (they came with the project's shared notes,
# CALIBRATION.md); peers_native.py runs them.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
PY=${PY:-python3}
BUILD=${BUILD:-$HERE/../../../target/peers}
mkdir -p "$BUILD"
MJ=$($PY -c "import mujoco,os;print(os.path.dirname(mujoco.__file__))")
CP=$($PY -c "import cmeel,os;print(os.path.join(os.path.dirname(os.path.dirname(cmeel.__file__)),'cmeel.prefix'))")
MJLIB=$(ls "$MJ"/libmujoco.so.* | head -1)
EIGEN=$(pkg-config --cflags eigen3)
DEFS="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DNDEBUG"
gcc -O2 -o "$BUILD/bench_mj" "$HERE/bench_mj.c" -I"$MJ/include" "$MJLIB" -Wl,-rpath,"$MJ"
for src in bench_pin bench_pin_chain; do
    g++ -std=c++17 -O3 $DEFS -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -I"$CP/include" $EIGEN \
        -o "$BUILD/$src" "$HERE/$src.cpp" -L"$CP/lib" -lpinocchio_default -Wl,-rpath,"$CP/lib"
done
g++ -std=c++17 -O3 $DEFS -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -I"$CP/include" $EIGEN \
    -o "$BUILD/bench_pin_robot" "$HERE/bench_pin_robot.cpp" -L"$CP/lib" -lpinocchio_default -lpinocchio_parsers \
    -Wl,-rpath,"$CP/lib"
echo "built into $BUILD"
