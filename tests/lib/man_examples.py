"""man_examples - the commands of the EXAMPLES section of an mdoc page.

usage: man_examples.py PAGE OUTDIR

Writes each command of the literal displays (.Bd -literal ... .Ed) of the
page's EXAMPLES section to OUTDIR/NNNN.sh, NNNN the page line where the
command starts, so that sorting the names gives the page's order; and
the output the page shows after a prompt line, if any, to OUTDIR/NNNN.out.

A line ending in a backslash, or in a pipe or && (a pipeline broken
across lines, as the shell reads it), continues on the next line; the
command is kept as written, newlines included (a backslash-newline
inside quotes, as in sed's 'a\\', must stay).  If any display line of the section
starts with "$ ", the page shows prompts: then only the prompt lines
(with "$ " stripped) and their continuations are commands, and the
other lines are the output shown, which is skipped.  A display of such
a page without any prompt line is an error, lest a command be skipped
silently; so is a roff escape or request this script does not know.

Standard library only: runs with any python3.
"""
import os
import re
import sys

ESCAPES = {
    "e": "\\", "&": "", "-": "-", "(aq": "'", "(dq": '"', "(ti": "~",
    "(ha": "^", "(rs": "\\", "(ga": "`", " ": " ",
}
ESC_RE = re.compile(r"\\(\(..|.)")


def die(page, line, msg):
    sys.stderr.write("man_examples: %s:%d: %s\n" % (page, line, msg))
    sys.exit(1)


def text_of(page, n, line):
    def sub(m):
        if m.group(1) not in ESCAPES:
            die(page, n, "unknown roff escape '\\%s'" % m.group(1))
        return ESCAPES[m.group(1)]
    return ESC_RE.sub(sub, line)


def displays(page):
    """Lists of (line number, text) of the EXAMPLES section's literal
    displays."""
    with open(page) as f:
        lines = f.read().split("\n")
    out, cur, section = [], None, None
    for n, line in enumerate(lines, 1):
        if cur is not None:
            if line.startswith(".Ed"):
                out.append(cur)
                cur = None
            elif line.startswith('.\\"'):
                continue
            elif line.startswith(".") or line.startswith("'"):
                die(page, n, "request inside an example display: " + line)
            else:
                cur.append((n, text_of(page, n, line)))
            continue
        if line.startswith(".Sh "):
            section = line[4:].strip().strip('"')
        elif line.startswith(".Bd") and section == "EXAMPLES":
            if "-literal" not in line.split():
                die(page, n, "display not -literal: " + line)
            cur = []
    if cur is not None:
        die(page, len(lines), "unterminated display")
    return out


def continued(t):
    t = t.rstrip()
    return t.endswith("\\") or t.endswith("|") or t.endswith("&&")


def commands(page):
    blocks = displays(page)
    prompts = any(t.startswith("$ ") for b in blocks for _, t in b)
    cmds = []
    for b in blocks:
        k, found = 0, False
        while k < len(b):
            n, t = b[k]
            if prompts and not t.startswith("$ "):
                if cmds and found:	# output shown after a prompt line
                    cmds[-1][2].append(t)
                k += 1
                continue
            if prompts:
                t = t[2:]
                found = True
            first, text = n, [t]
            while continued(t) and k + 1 < len(b):
                k += 1
                t = b[k][1]
                text.append(t)
            if continued(t):
                die(page, b[k][0], "continuation at the end of a display")
            k += 1
            if "".join(text).strip():
                cmds.append((first, "\n".join(text), []))
        if prompts and not found:
            die(page, b[0][0] if b else 0,
                "display without a '$ ' prompt in a page that uses them")
    return cmds


def main():
    if len(sys.argv) != 3:
        sys.stderr.write("usage: man_examples.py PAGE OUTDIR\n")
        sys.exit(2)
    page, outdir = sys.argv[1:]
    os.makedirs(outdir, exist_ok=True)
    for n, cmd, shown in commands(page):
        with open(os.path.join(outdir, "%04d.sh" % n), "w") as f:
            f.write(cmd + "\n")
        if shown:
            with open(os.path.join(outdir, "%04d.out" % n), "w") as f:
                f.write("\n".join(shown) + "\n")


if __name__ == "__main__":
    main()
