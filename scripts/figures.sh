#!/usr/bin/env bash
# Regenerates docs/figures/*.svg: the paper's Figs. 5-10 (yaw rate and radius against the
# swept parameter) for Patterns I, II, III, IV-a and IV-b under the default (calibrated)
# model, the trajectory of a Pattern IV turn with its fitted circle, a square course of
# waypoints swum under closed-loop control, and Pattern III under every theory in models/.
# Usage: bash scripts/figures.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p tursiops-cli
T=target/release/tursiops
out=docs/figures
mkdir -p "$out"
$T plot --pattern I --freq 0.5,1,1.5,2 --duration 300 --svg "$out/pattern-I.svg"
$T plot --pattern II --freq 0.5,1,1.5,2 --duration 300 --svg "$out/pattern-II.svg"
$T plot --pattern III --head-deg 10,20,30,40 --duration 300 --svg "$out/pattern-III.svg"
$T plot --pattern IV --freq 1 --head-deg 10,20,30,40 --duration 300 --svg "$out/pattern-IV-a.svg"
$T plot --pattern IV --head-deg 30 --freq 0.5,1,1.5,2 --duration 300 --svg "$out/pattern-IV-b.svg"
$T plot --models models/paper-quasi-steady.toml,models/hull.toml,models/lighthill.toml,models/lighthill-slender.toml,models/unsteady-foil.toml \
  --pattern III --head-deg 10,20,30,40 --duration 300 --svg "$out/compare-III.svg"
tmp=$(mktemp -d)
$T simulate --pattern IV --head-deg 30 --freq 1 --out "$tmp/iv.csv" > /dev/null
$T plot --trajectory "$tmp/iv.csv" --svg "$out/trajectory-IV.svg"
$T track --waypoints "2,0;2,2;0,2;0,0" --out "$tmp/square.csv" > /dev/null
$T plot --trajectory "$tmp/square.csv" --svg "$out/square-course.svg"
rm -rf "$tmp"
