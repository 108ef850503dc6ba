# The keypoint error table of run.sh and propagate.sh: reads COUNT (lines "SET ok|refused") then
# ERRORS (lines "SET KEYPOINT ERROR_CM"); prints a markdown table body, one column per set
# (0 .. nsets-1): per keypoint mean / worst, then the mean / worst over all keypoints, and the
# annotated / refused counts.  awk -v nsets=N -f table.awk COUNT ERRORS
FNR == NR { if ($2 == "ok") ok[$1]++; else bad[$1]++; next }
{ k = $2; s = $1; if (!(k in seen)) { seen[k] = 1; order[++nk] = k }
  sum[s, k] += $3; cnt[s, k]++; if ($3 > mx[s, k]) mx[s, k] = $3
  tot[s] += $3; tn[s]++; if ($3 > worst[s]) worst[s] = $3 }
END {
  for (i = 1; i <= nk; i++) { k = order[i]; line = "| " k " |"
    for (s = 0; s < nsets; s++) line = line (cnt[s, k] ? sprintf(" %.1f / %.1f |", sum[s, k] / cnt[s, k], mx[s, k]) : " - |")
    print line }
  line = "| **mean / worst** |"
  for (s = 0; s < nsets; s++) line = line (tn[s] ? sprintf(" **%.1f / %.1f** |", tot[s] / tn[s], worst[s]) : " - |")
  print line
  line = "| annotated / refused |"
  for (s = 0; s < nsets; s++) line = line sprintf(" %d / %d |", ok[s], bad[s])
  print line
}
