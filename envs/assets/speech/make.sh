#!/usr/bin/env bash
# Makes the spoken commands of the rooms task's speech goals: "Go to the <colour> room." for each
# room colour in three espeak-ng voices, as 16 kHz mono 16-bit WAVs trimmed of silence.
# Needs espeak-ng and sox (Debian: apt-get install -y espeak-ng sox). Run from any directory;
# the WAVs land beside this script as <colour>_<voice>.wav.
set -euo pipefail
cd "$(dirname "$0")"

# name:espeak voice:pitch (0-99):words per minute
voices=("us:en-us:45:150" "female:en-us+f3:60:160" "gb:en-gb+m3:35:140")
for colour in green blue yellow; do
  for entry in "${voices[@]}"; do
    IFS=: read -r name voice pitch speed <<< "$entry"
    raw="$(mktemp --suffix=.wav)"
    espeak-ng -v "$voice" -p "$pitch" -s "$speed" -w "$raw" "Go to the $colour room."
    # Resample espeak's 22050 Hz to 16 kHz mono 16-bit without dither (so reruns give the same
    # bytes), then cut the silence at both ends.
    sox "$raw" -D -r 16000 -c 1 -b 16 -e signed-integer "${colour}_${name}.wav" \
      silence 1 0.01 0.5% reverse silence 1 0.01 0.5% reverse
    rm -f "$raw"
  done
done
