#!/bin/bash
# test_config_doc.sh — docs/config.md is exactly what the parameter table
# generates (`dentsim config --markdown`), and --help-config lists every key
# of the JSON dump, so the documentation cannot drift from the parser.
. "$DS_SOURCE_DIR/tests/lib.sh"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$DENTSIM" config --markdown > "$T/config.md"
if diff -u "$DS_SOURCE_DIR/docs/config.md" "$T/config.md" > "$T/diff"; then
  ok "docs/config.md equals the generated key table"
else
  fail "docs/config.md is stale; regenerate with 'dentsim config --markdown > docs/config.md': $(head -20 "$T/diff")"
fi
"$DENTSIM" config > "$T/cfg.json"
"$DENTSIM" --help-config > "$T/help.txt"
missing=$(json_get "$T/cfg.json" "' '.join(s+'.'+k for s in j if isinstance(j[s],dict) for k in j[s])")
missing_dent=$(json_get "$T/cfg.json" "' '.join('dent.'+k for k in j['dents'][0])")
n=0; bad=""
for name in $missing $missing_dent; do
  n=$((n + 1))
  grep -qF -- "\`$name\`" "$T/config.md" || bad="$bad $name"
  grep -qE -- "^  ${name#*.} +=" "$T/help.txt" || bad="$bad help:$name"
done
if [ "$n" -ge 45 ] && [ -z "$bad" ]; then ok "all $n keys of the JSON dump are documented"; else fail "undocumented keys ($n):$bad"; fi
finish
