#!/usr/bin/env python3
"""Every relative link in the project's Markdown resolves inside the repository.

Checked in each Markdown file: inline links and images ([text](target), ![alt](target)), reference definitions
([id]: target) and the src/href of HTML tags. A relative target must name a file or folder that exists and lies
inside the repository root (a link that climbs out of it, `../elsewhere/x.md` from the top, fails even when the file
exists there: a clone of this repository alone would not have it). An #anchor must match a heading of the target
Markdown file (or of the file itself for `#anchor`), by GitHub's rule: the heading's text without its Markdown
(code ticks, emphasis, links), lower-cased, every character that is not a letter, digit, space, '-' or '_'
removed, spaces turned into '-', and a repeated heading numbered -1, -2, ...; explicit <a name/id="..."> anchors
count too. http(s) and mailto links are allowed and not fetched; any other scheme and absolute paths fail. Links
inside code (fenced blocks and `code spans`) are text, not links.

Usage: check_markdown_links.py [--root DIR] [FILE_OR_FOLDER...]
  Without files: every *.md under the root, leaving out .git, build*/, out/, node_modules/ and test/lint/fixtures/.
  The root defaults to the repository this script is in. Prints each broken link as file:line: target: problem and
  exits 1 if there is one, 0 if not, 2 on a usage error. Needs only python3 (python3-minimal's standard library).
Run by ctest (label lint): test_lint_markdown_links over the tree, test_lint_markdown_links_selftest on a temporary
tree with a deliberately broken link.
"""
import os
import re
import sys
import urllib.parse

SKIP_DIRS = {".git", "out", "node_modules"}
SKIP_PATHS = {os.path.join("test", "lint", "fixtures")}
ALLOWED_SCHEMES = ("http://", "https://", "mailto:")


def usage(message):
    print("check_markdown_links.py: " + message, file=sys.stderr)
    sys.exit(2)


def blank_code(text):
    """The text with fenced code blocks and code spans replaced by spaces (newlines kept for line numbers)."""
    out = []
    fence = None
    for line in text.splitlines(keepends=True):
        stripped = line.lstrip(" ")
        marker = re.match(r"(`{3,}|~{3,})", stripped)
        if fence is None and marker and len(line) - len(stripped) <= 3:
            fence = marker.group(1)[0] * len(marker.group(1))
            out.append(re.sub(r"[^\n]", " ", line))
            continue
        if fence is not None:
            if stripped.startswith(fence) and stripped.strip().strip(fence[0]) == "":
                fence = None
            out.append(re.sub(r"[^\n]", " ", line))
            continue
        out.append(line)
    text = "".join(out)
    # Code spans: a run of backticks up to the next run of the same length (within a paragraph).
    return re.sub(r"(`+)(?:(?!\1).)+?\1", lambda m: re.sub(r"[^\n]", " ", m.group(0)), text, flags=re.S)


def heading_text_to_slug(text):
    text = re.sub(r"<[^>]+>", "", text)                      # HTML tags
    text = re.sub(r"!\[([^\]]*)\]\([^)]*\)", r"\1", text)     # images
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)      # links: their text
    text = text.replace("`", "").replace("*", "")
    text = text.strip().lower()
    text = "".join(c for c in text if c.isalnum() or c in " -_")
    return text.replace(" ", "-")


def anchors_of(path, cache={}):
    if path in cache:
        return cache[path]
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    lines = blank_code(text).splitlines()
    raw = text.splitlines()
    slugs, seen = set(), {}
    for i, line in enumerate(lines):
        m = re.match(r" {0,3}(#{1,6})\s+(.*?)\s*#*\s*$", line)
        heading = None
        if m:
            heading = raw[i][raw[i].index("#") + len(m.group(1)):].strip()
            heading = re.sub(r"\s+#+\s*$", "", heading)
        elif i + 1 < len(lines) and line.strip() and re.match(r" {0,3}(=+|-+)\s*$", lines[i + 1]) \
                and not re.match(r"\s*([-*+]\s|\||\d+\.\s)", line) and "|" not in lines[i + 1]:
            heading = raw[i].strip()
        if heading is None:
            continue
        slug = heading_text_to_slug(heading)
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        slugs.add(slug if n == 0 else "%s-%d" % (slug, n))
    for m in re.finditer(r"<a\s[^>]*(?:name|id)\s*=\s*[\"']([^\"']+)[\"']", text):
        slugs.add(m.group(1))
    cache[path] = slugs
    return slugs


def link_targets(text):
    """(offset, target) for every link destination outside code."""
    text = blank_code(text)
    found = []
    for m in re.finditer(r"\]\(", text):
        i = m.end()
        while i < len(text) and text[i] in " \t\n":
            i += 1
        if i < len(text) and text[i] == "<":
            j = text.find(">", i)
            if j < 0:
                continue
            found.append((m.start(), text[i + 1:j]))
            continue
        depth, j = 0, i
        while j < len(text) and not text[j].isspace():
            if text[j] == "(":
                depth += 1
            elif text[j] == ")":
                if depth == 0:
                    break
                depth -= 1
            j += 1
        if j > i:
            found.append((m.start(), text[i:j]))
    for m in re.finditer(r"(?m)^ {0,3}\[[^\]]+\]:\s*<?([^\s>]+)>?", text):
        found.append((m.start(1), m.group(1)))
    for m in re.finditer(r"<(?:img|a|source)\s[^>]*?(?:src|href)\s*=\s*[\"']([^\"']*)[\"']", text, flags=re.I):
        found.append((m.start(1), m.group(1)))
    return found


def check_file(path, root):
    problems = []
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    rel_path = os.path.relpath(path, root)
    for offset, target in link_targets(text):
        line = text.count("\n", 0, offset) + 1
        where = "%s:%d: %s" % (rel_path, line, target)
        if target.startswith(ALLOWED_SCHEMES):
            continue
        if re.match(r"[A-Za-z][A-Za-z0-9+.-]*:", target):
            problems.append(where + ": a scheme other than http(s) or mailto")
            continue
        file_part, _, anchor = target.partition("#")
        file_part = urllib.parse.unquote(file_part.split("?")[0])
        if file_part.startswith("/"):
            problems.append(where + ": an absolute path (write it relative to this file)")
            continue
        resolved = os.path.realpath(os.path.join(os.path.dirname(path), file_part)) if file_part else \
            os.path.realpath(path)
        if os.path.commonpath([resolved, root]) != root:
            problems.append(where + ": outside the repository")
            continue
        if not os.path.exists(resolved):
            problems.append(where + ": no such file or folder")
            continue
        if anchor:
            if not resolved.endswith(".md") or not os.path.isfile(resolved):
                problems.append(where + ": an anchor into something that is not a Markdown file")
            elif urllib.parse.unquote(anchor) not in anchors_of(resolved):
                problems.append(where + ": no heading with the anchor #" + anchor + " in " +
                                os.path.relpath(resolved, root))
    return problems


def markdown_files(folder, root):
    result = []
    for dirpath, dirnames, filenames in os.walk(folder):
        rel = os.path.relpath(dirpath, root)
        dirnames[:] = sorted(d for d in dirnames if d not in SKIP_DIRS and not d.startswith("build")
                             and os.path.normpath(os.path.join(rel, d)) not in SKIP_PATHS)
        result += [os.path.join(dirpath, f) for f in sorted(filenames) if f.endswith(".md")]
    return result


def main(argv):
    root = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    paths = []
    args = iter(argv)
    for a in args:
        if a == "--root":
            root = os.path.realpath(next(args, None) or usage("--root needs a folder"))
        elif a.startswith("-") and a != "-":
            usage("unknown option " + a)
        else:
            paths.append(a)
    if not os.path.isdir(root):
        usage("no such folder: " + root)
    files = []
    for p in paths or [root]:
        if os.path.isfile(p):
            files.append(os.path.realpath(p))
        elif os.path.isdir(p):
            files += markdown_files(os.path.realpath(p), root)
        else:
            usage("no such file or folder: " + p)
    if not files:
        usage("no Markdown files under: " + " ".join(paths or [root]))
    problems = []
    for f in files:
        problems += check_file(f, root)
    for p in problems:
        print(p)
    if problems:
        print("check_markdown_links.py: %d broken link(s) in %d file(s)" % (len(problems), len(files)),
              file=sys.stderr)
        return 1
    print("check_markdown_links.py: every link of %d Markdown file(s) resolves inside %s" %
          (len(files), os.path.basename(root) or root))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
