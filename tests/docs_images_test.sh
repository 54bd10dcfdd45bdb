#!/bin/sh
# Every image README.md and docs/*.md show (Markdown ![alt](file), a title after the file
# allowed) is in the source tree, and committed where the tree is a git checkout: the plots
# and screenshots, not only drawn on the machine that measured them. Remote images are not
# checked. Usage: docs_images_test.sh SOURCE_DIR
set -e
cd "$1"
git=no
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then git=yes; fi
list=$(mktemp)
trap 'rm -f "$list"' EXIT
n=0
for md in README.md docs/*.md; do
    # ![alt](file "title") -> file
    grep -o '!\[[^]]*\]([^)]*)' "$md" | sed 's/^[^(]*(//; s/)$//; s/[[:space:]]\{1,\}".*"$//' \
        > "$list" || true
    while IFS= read -r f; do
        case "$f" in http://* | https://*) continue ;; esac
        p="$(dirname "$md")/$f"
        n=$((n + 1))
        if ! test -f "$p"; then
            echo "$md shows $f, which is not there"
            exit 1
        fi
        if [ $git = yes ] && ! git ls-files --error-unmatch "$p" >/dev/null 2>&1; then
            echo "$md shows $f, which is not committed"
            exit 1
        fi
    done < "$list"
done
# The pattern must still find the images the docs are known to show.
test $n -ge 5
