# A bus log written by the project's candump-format writer (the tap on the simulator's in-process bus, 258
# frames of Pat's motor bus) is replayed by can-utils' canplayer onto vcan0; candump on a second socket sees
# exactly the logged frames, in order.
binary=/opt/rmpwbc/bin/test_candump_log
[ -x "$binary" ] || { echo "test_candump_log not built"; exit 77; }
RMPWBC_BUS_LOG=/tmp/bus.log "$binary" --gtest_filter='CandumpBusTap.LogsEveryFrameOfTheInProcessBusInOrder' \
  > /tmp/test_candump_log.out 2>&1 || { cat /tmp/test_candump_log.out; exit 1; }
candump -L vcan0 > /tmp/replayed.log &
dump=$!
sleep 0.3
canplayer -I /tmp/bus.log vcan0=can0 || { echo "canplayer refused the log"; exit 1; }
sleep 0.5
kill $dump
logged=$(wc -l < /tmp/bus.log)
replayed=$(wc -l < /tmp/replayed.log)
echo "bus-log: $logged frames logged, $replayed seen on vcan0 after canplayer"
# Field 3 is id#data; the times differ (replay time vs simulated time).
cut -d' ' -f3 /tmp/bus.log > /tmp/logged.frames
cut -d' ' -f3 /tmp/replayed.log > /tmp/replayed.frames
[ "$logged" -gt 0 ] && cmp /tmp/logged.frames /tmp/replayed.frames || { echo "replayed frames differ"; exit 1; }
