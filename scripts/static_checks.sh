#!/usr/bin/env bash
# Checks on the package itself, written as a JUnit file so `make test` counts them:
#   - catkin_lint passes on the package (no errors, no warnings);
#   - the core stays ROS-free: no ros/, tf2_ros/, rosbag/, cv_bridge/ or *_msgs/ include in
#     include/sar_slam/core or src/core;
#   - every launch, rostest, URDF file and package.xml is well-formed XML.
# usage: static_checks.sh RESULTS_DIR [PACKAGE_PATH]
# PACKAGE_PATH is the package as catkin sees it (the workspace's src/sar_slam link): catkin_lint
# insists that the folder is named after the package, and a clone may be called anything.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:?usage: static_checks.sh RESULTS_DIR [PACKAGE_PATH]}"
package="${2:-$root}"
mkdir -p "$out"
xml="$out/static_checks.xml"
cases=""
failures=0

escape() { sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g'; }

add_case() {  # name, status (0 ok), message
  if [[ "$2" -eq 0 ]]; then
    cases+="  <testcase classname=\"static_checks\" name=\"$1\"/>"$'\n'
  else
    failures=$((failures + 1))
    cases+="  <testcase classname=\"static_checks\" name=\"$1\"><failure message=\"$1 failed\">$(printf '%s' "$3" | escape)</failure></testcase>"$'\n'
    printf 'static check %s failed:\n%s\n' "$1" "$3" >&2
  fi
}

lint=$(catkin_lint -W2 --strict "$package" 2>&1); status=$?
add_case catkin_lint "$status" "$lint"

leaks=$(grep -rnE '#include[[:space:]]*[<"](ros/|tf2_ros/|rosbag/|cv_bridge/|image_transport/|[a-z_0-9]+_msgs/)' \
  "$root/include/sar_slam/core" "$root/src/core" 2>/dev/null)
[[ -z "$leaks" ]]; add_case core_is_ros_free $? "$leaks"

# roslaunch rejects a launch or test file that is not well-formed XML (a '--' inside a comment is
# enough) only when it is started; check them all here.
malformed=""
for file in "$root"/launch/*.launch "$root"/test/rostest/*.test "$root"/urdf/*.urdf "$root"/package.xml; do
  [[ -e "$file" ]] || continue
  err=$(/usr/bin/python3 -c 'import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])' "$file" 2>&1 | tail -n 1) \
    || malformed+="${file#"$root"/}: $err"$'\n'
done
[[ -z "$malformed" ]]; add_case xml_well_formed $? "$malformed"

total=3
{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo "<testsuite name=\"static_checks\" tests=\"$total\" failures=\"$failures\">"
  printf '%s' "$cases"
  echo '</testsuite>'
} > "$xml"
echo "static checks: $((total - failures)) of $total passed ($xml)"
