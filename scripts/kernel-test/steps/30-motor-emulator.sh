# pat-motor-emulator on vcan0, driven by can-utils alone: it answers each frame for a motor that replies (ids
# 1 and 3), stays silent for --silent-motor 2, survives the interface going down and up, and its counters at
# SIGTERM equal what candump saw from a second socket.
emulator=/opt/rmpwbc/bin/pat-motor-emulator
[ -x "$emulator" ] || { echo "pat-motor-emulator not built"; exit 77; }
fail() { echo "motor-emulator: $*"; echo "--- emulator output"; cat /tmp/emulator.out; echo "--- replies"; cat /tmp/replies.log; exit 1; }

candump -D -L vcan0,000:7FF > /tmp/replies.log 2>/dev/null &
dump=$!
"$emulator" --interface vcan0 --silent-motor 2 --physics-rate 4000 > /tmp/emulator.out 2>&1 &
emulator_pid=$!
sleep 0.5
cansend vcan0 001#FFFFFFFFFFFFFFFC   # motor 1: enter motor mode
cansend vcan0 002#FFFFFFFFFFFFFFFC   # motor 2 (silent): taken, never answered
cansend vcan0 001#7FFF7FF000000800   # motor 1: a command (zero gains, zero torque)
cansend vcan0 123#0102               # not a motor id: the emulator's kernel filter drops it
sleep 0.3
ip link set vcan0 down
sleep 0.3
ip link set vcan0 up
sleep 0.3
cansend vcan0 003#FFFFFFFFFFFFFFFC   # after the outage: motor 3 answers
sleep 0.5
kill -TERM $emulator_pid
wait $emulator_pid || fail "exit status $? after SIGTERM (expected 0)"
kill $dump
cat /tmp/emulator.out

value() { sed -n "s/^$1: \([0-9]*\).*/\1/p" /tmp/emulator.out; }
[ "$(value frames_received)" = 4 ] || fail "frames_received $(value frames_received), expected 4"
[ "$(value replies_sent)" = 3 ] || fail "replies_sent $(value replies_sent), expected 3"
[ "$(value link_down_events)" = 1 ] || fail "link_down_events $(value link_down_events), expected 1"
replies=$(wc -l < /tmp/replies.log)
[ "$replies" = "$(value replies_sent)" ] || fail "candump saw $replies replies, the emulator sent $(value replies_sent)"
# Each reply carries the answering motor's id in its first byte: 1, 1, 3.
ids=$(sed -n 's/.* 000#\(..\).*/\1/p' /tmp/replies.log | tr '\n' ' ')
[ "$ids" = "01 01 03 " ] || fail "reply motor ids '$ids', expected '01 01 03 '"
grep -q "^motor 2 left_hip: frames 1 " /tmp/emulator.out || fail "the silent motor did not take its frame"
echo "motor-emulator: 4 frames taken, 3 replies (motor 2 silent), candump agrees, survived down/up"
