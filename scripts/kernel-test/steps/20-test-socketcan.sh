# The project's SocketCAN tests on a real kernel CAN stack with vcan0: every test must run, none may skip
# (on the build machine, whose kernel has no CAN, the vcan tests skip).
binary=/opt/rmpwbc/bin/test_socketcan
[ -x "$binary" ] || { echo "test_socketcan not built"; exit 77; }
"$binary" --gtest_brief=0 > /tmp/test_socketcan.log 2>&1
status=$?
cat /tmp/test_socketcan.log
[ $status -eq 0 ] || exit 1
if grep -q '^\[  SKIPPED \]' /tmp/test_socketcan.log; then
  echo "some SocketCAN tests skipped on the bench: they must run here"
  exit 1
fi
grep -q '^\[       OK \] SocketCan.LoopbackOnVcanWhenAvailable' /tmp/test_socketcan.log || exit 1
