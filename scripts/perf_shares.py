#!/usr/bin/env python3
"""Where a `pgs` run spends its time, from `perf record -g` samples of a binary built with frame
pointers (scripts/profile.sh builds and records it).

Each sample goes to the first of these its call chain reaches, leaf to root:

  convolution   our convolutions (models::conv), burn's conv / pooling / batch-norm kernels
  environment   the environments crate (perceptual_goals_envs)
  networks      the rest of the tensor work: MLP products, losses, autodiff, optimizers
  bookkeeping   everything else: replay buffers, data, evaluation loops, I/O, plots

A leaf in gemm or a tensor kernel is attributed by the frames above it, so a product inside a
convolution counts as convolution and one inside a Linear layer as networks.

Usage: perf script -i perf.data -F comm,tid,ip,sym | scripts/perf_shares.py
Prints one line per category: its share of the samples and the sample count.
"""

import re
import sys

CONVOLUTION = re.compile(
    r"perceptual_goals_models::conv::|burn_flex::ops::conv|conv2d|conv_transpose|"
    r"max_pool|avg_pool|batch_norm|patch_columns|conv_gemm"
)
ENVIRONMENT = re.compile(r"perceptual_goals_envs::")
NETWORKS = re.compile(
    r"gemm|burn_|macerator|perceptual_goals_models::|HostAdam|host_adam|"
    r"__expf|__logf|expf|logf"
)
ORDER = ["convolution", "environment", "networks", "bookkeeping"]


def category(frames):
    """The category of one sample's call chain (leaf first)."""
    if any(CONVOLUTION.search(f) for f in frames):
        return "convolution"
    if any(ENVIRONMENT.search(f) for f in frames):
        return "environment"
    if any(NETWORKS.search(f) for f in frames):
        return "networks"
    return "bookkeeping"


def samples(lines):
    """The call chains of `perf script` output: a header line, then one frame per line, then a
    blank line."""
    frames = None
    for line in lines:
        line = line.rstrip("\n")
        if not line.strip():
            if frames is not None:
                yield frames
            frames = None
        elif frames is None:
            frames = []
        else:
            frames.append(line.strip())
    if frames is not None:
        yield frames


def main():
    counts = dict.fromkeys(ORDER, 0)
    for frames in samples(sys.stdin):
        counts[category(frames)] += 1
    total = sum(counts.values())
    if total == 0:
        sys.exit("no samples on standard input (pipe `perf script` output in)")
    for name in ORDER:
        print(f"{name:12} {100.0 * counts[name] / total:5.1f}%  {counts[name]:8d} samples")


if __name__ == "__main__":
    main()
