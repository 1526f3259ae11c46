# The bench must run the robot's kernel flavour: PREEMPT_RT (uname -v says so, e.g. "#1 SMP PREEMPT_RT Debian ...").
version=$(uname -v)
echo "uname -v: $version"
case "$version" in
  *PREEMPT_RT*) exit 0 ;;
  *) echo "not a PREEMPT_RT kernel"; exit 1 ;;
esac
