#!/usr/bin/env bash
# End-to-end `bispec measure` on Gadget-1/2 binary snapshots, written here by a small Perl program
# (perl-base is part of every Debian system) independently of the library's own writer: SnapFormat 1
# and 2, both byte orders, one file and several pieces named by a piece or the stem, kpc/h and Mpc/h
# must all give the table of the plain little-endian file, as a plain process and at 2 ranks; and
# damaged files must end every rank with one `bispec:` line naming the file, writing nothing.
# Usage: bash gadget_binary.sh BISPEC MPIEXEC "MPIEXEC FLAGS"
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../support/regression_harness.bash
source "$here/../support/regression_harness.bash" "$@"
mkdir "$work/out"

# write_snapshot STEM FORMAT(1|2) ENDIAN(little|big) PRECISION(f|d) PIECES KPC(0|1): 16^3 type-1
# particles, a displaced lattice in a 100 Mpc/h box (some outside it: the reader wraps them).
write_snapshot() {
  perl - "$@" <<'PERL'
use strict; use warnings;
my ($stem, $format, $endian, $precision, $pieces, $kpc) = @ARGV;
my $e = $endian eq 'big' ? '>' : '<';
my ($side, $box, $scale) = (16, 100.0, $kpc ? 1000.0 : 1.0);
my $two_pi = 8 * atan2(1, 1);
my @pos;
for my $i (0 .. $side - 1) { for my $j (0 .. $side - 1) { for my $k (0 .. $side - 1) {
  my ($x, $y, $z) = map { ($_ + 0.5) * $box / $side } ($i, $j, $k);
  my $d = 3.0 * sin($two_pi * $y / $box) + 2.0 * cos($two_pi * 2 * $z / $box) * sin($two_pi * $x / $box);
  push @pos, [$x + $d, $y + 0.3 * $d * $d, $z - $d];
}}}
my $n = scalar @pos;
sub record {
  my ($label, $data) = @_;
  my $bytes = length $data;
  my $out = $format == 2 ? pack("L$e", 8) . $label . pack("L$e L$e", $bytes + 8, 8) : '';
  return $out . pack("L$e", $bytes) . $data . pack("L$e", $bytes);
}
for my $p (0 .. $pieces - 1) {
  my $first = int($n / $pieces) * $p + ($p < $n % $pieces ? $p : $n % $pieces);
  my $q = $p + 1;
  my $last = int($n / $pieces) * $q + ($q < $n % $pieces ? $q : $n % $pieces);
  my $count = $last - $first;
  my $header = pack("l$e" x 6, 0, $count, 0, 0, 0, 0) . pack("d$e" x 6, 0, 1.0, 0, 0, 0, 0)
             . pack("d$e d$e l$e l$e", 0.5, 1.0, 0, 0) . pack("L$e" x 6, 0, $n, 0, 0, 0, 0)
             . pack("l$e l$e", 0, $pieces) . pack("d$e" x 4, $box * $scale, 0.279, 0.721, 0.7)
             . pack("l$e l$e", 0, 0) . pack("L$e" x 6, 0, 0, 0, 0, 0, 0);
  $header .= "\0" x (256 - length $header);
  my $f = $precision eq 'd' ? "d$e" : "f$e";
  my $positions = join '', map { pack($f x 3, map { $_ * $scale } @{$pos[$_]}) } ($first .. $last - 1);
  my $ids = join '', map { pack("L$e", $_ + 1) } ($first .. $last - 1);
  my $name = $pieces == 1 ? $stem : "$stem.$p";
  open(my $fh, '>:raw', $name) or die "$name: $!";
  print $fh record('HEAD', $header), record('POS ', $positions),
            record('VEL ', "\0" x length $positions), record('ID  ', $ids);
  close $fh or die "$name: $!";
}
PERL
}

# patch_int FILE OFFSET VALUE: a little-endian 32-bit integer written over FILE's bytes at OFFSET.
patch_int() {
  perl -e 'open(my $f, "+<:raw", $ARGV[0]) or die; seek($f, $ARGV[1], 0); print $f pack("l<", $ARGV[2]);' "$@"
}

write_snapshot g1_le 1 little d 1 0
write_snapshot g1_be 1 big d 1 0
write_snapshot g2_le_kpc 2 little d 4 1
write_snapshot g2_be 2 big d 3 0
write_snapshot g1_float 1 little f 1 0

# Positive controls: every layout measures to the table of g1_le (rows compared to 6 digits).
rows() { grep -v '^#' "$1" | awk 'NF { for (i = 1; i <= NF; ++i) printf "%.6g ", $i; print "" }'; }
measure_ok() {
  local launch=$1 input=$2 out=$3
  shift 3
  local -a launcher=()
  [ "$launch" = plain ] || launcher=("$mpiexec" "${mpiexec_flags[@]}" -np "$launch")
  timeout 60 "${launcher[@]}" "$bispec" measure --quiet --input "$input" --ngrid 16 --dk 1 --mas tsc \
    --output "$work/out/$out.h5" --text "$work/out/$out.txt" "$@" > "$work/logs/ok" 2>&1 &&
    [ -s "$work/out/$out.txt" ]
}
if ! measure_ok plain g1_le reference; then
  echo "FAIL reference run on g1_le"; cat "$work/logs/ok"; exit 1
fi
if [ "$(rows "$work/out/reference.txt" | wc -l)" -lt 10 ]; then
  echo "FAIL reference table has fewer than 10 rows"; exit 1
fi
for launch in plain 2; do
  for input in g1_le g1_be g2_le_kpc g2_le_kpc.2 g2_be g2_be.1; do
    out="${input}_$launch"
    if ! measure_ok "$launch" "$input" "$out"; then
      echo "FAIL [$launch] $input did not measure"; cat "$work/logs/ok"; failures=$((failures + 1))
    elif [ "$(rows "$work/out/$out.txt")" != "$(rows "$work/out/reference.txt")" ]; then
      echo "FAIL [$launch] $input: table differs from g1_le"; failures=$((failures + 1))
    else
      echo "PASS [$launch] $input measures like g1_le"
    fi
  done
done
# Float positions differ from double ones by ~1e-7: the run must work and P stay within 1e-4.
if measure_ok 2 g1_float float --format gadget; then
  worst=$(paste <(rows "$work/out/reference.txt") <(rows "$work/out/float.txt") | awk '
    { n = NF / 2; for (i = 1; i <= n; ++i) { a = $i; b = $(i + n); d = a - b; if (d < 0) d = -d;
      s = (a < 0 ? -a : a); if (s > 0 && d / s > w) w = d / s } } END { printf "%.3g", w + 0 }')
  if awk -v w="$worst" 'BEGIN { exit !(w < 1e-4) }'; then
    echo "PASS [2] float positions give the double table to $worst"
  else
    echo "FAIL [2] float positions differ from double ones by $worst"; failures=$((failures + 1))
  fi
else
  echo "FAIL [2] g1_float did not measure"; cat "$work/logs/ok"; failures=$((failures + 1))
fi

# Damaged copies. Format 1 little-endian double: header payload at 4 (num_files at 4 + 124),
# POS marker at 264, payload 268 .. 268 + 24 * 4096 = 98572, closing marker there.
cp g1_le truncated && truncate -s 50000 truncated
cp g1_le bad_marker && patch_int bad_marker 98572 7
cp g1_le no_files && patch_int no_files 128 0
cp g1_le claims_more && patch_int claims_more 8 4097 && patch_int claims_more 104 4097
write_snapshot missing 2 big d 3 0 && rm missing.1
: > empty
printf 'previous result, must survive\n' > kept.h5

for launch in plain 1 2; do
  check "$launch" "truncated in POS" "truncated" --input truncated --ngrid 16 --output bk.h5
  check "$launch" "closing marker differs" "bad_marker" --input bad_marker --ngrid 16 --output bk.h5
  check "$launch" "num_files = 0" "no_files" --input no_files --ngrid 16 --output bk.h5
  check "$launch" "header claims more particles than POS holds" "claims_more" --input claims_more --ngrid 16 --output bk.h5
  check "$launch" "missing piece" "missing.1" --input missing --ngrid 16 --output bk.h5
  check "$launch" "empty file as gadget" "empty" --input empty --format gadget --ngrid 16 --output bk.h5
  check "$launch" "binary snapshot read as HDF5" "g1_le" --input g1_le --format gadget-hdf5 --ngrid 16 --output bk.h5
  check "$launch" "valid input, existing output" "kept.h5" --input g1_le --ngrid 16 --output kept.h5
done

finish gadget_binary
