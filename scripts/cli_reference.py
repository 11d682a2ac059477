#!/usr/bin/env python3
"""docs/cli.md from the program's own help: every command, flag, value, default and range.

    scripts/cli_reference.py build/bubble > docs/cli.md
    scripts/cli_reference.py build/bubble --check docs/cli.md   # exit 1 when the file is stale

The help is the one source: the flags' texts carry their units and defaults, and the settings
that a scene file shares carry their accepted range ("[0 to 0.01]"), from the one range table.
"""
import re
import subprocess
import sys

HELP_COLUMN = 30  # where renderer/app/cli.cpp's helpText starts an option's description
RANGE = re.compile(r"^(.*) \[(\S+) to (\S+)\]$")


def help_text(bubble, *command):
    run = subprocess.run([bubble, *command, "--help"], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"cli_reference: `bubble {' '.join(command)} --help` exited {run.returncode}: {run.stderr}")
    return run.stdout


def option_row(line):
    """(flag, value, description) of one option line."""
    if len(line) > HELP_COLUMN and line[HELP_COLUMN - 1] == " " and line[HELP_COLUMN] != " ":
        left, text = line[:HELP_COLUMN].split(), line[HELP_COLUMN:]
    else:  # a name too long for the column: one space before the description
        words = line.split()
        take = 2 if len(words) > 2 and not re.search(r"[a-z]", words[1]) else 1
        left, text = words[:take], " ".join(words[take:])
    return left[0], (left[1] if len(left) > 1 else ""), text.strip()


def sections(text):
    """The usage line, the description and {section title: [option lines]} of a help text."""
    lines = text.rstrip("\n").split("\n")
    usage = lines[0].removeprefix("usage: ")
    description, options, title = [], {}, None
    for line in lines[1:]:
        if re.fullmatch(r"[a-z ]+:", line):
            title = line[:-1]
            options[title] = []
        elif title and line.startswith("  --"):
            options[title].append(option_row(line))
        elif title is None:
            description.append(line)
    return usage, "\n".join(description).strip(), options


def escape(text):
    return text.replace("|", "\\|")


def option_table(rows):
    out = ["| flag | value | what it does | range |", "|---|---|---|---|"]
    for flag, value, text in rows:
        accepted = ""
        if m := RANGE.match(text):
            text, accepted = m.group(1), f"{m.group(2)} to {m.group(3)}"
        out.append(f"| `{flag}` | {('`' + escape(value) + '`') if value else ''} | {escape(text)} | {accepted} |")
    return out


def reference(bubble):
    top = help_text(bubble)
    commands = re.findall(r"^  ([a-z]+)  +(.*)$", top.split("commands:")[1].split("\n\n")[0], re.M)
    out = [
        "# The `bubble` command",
        "",
        "Every command, its flags, their values, defaults and units, and the accepted range of the",
        "settings a scene file shares (`extras.bubble`, [scene-format.md](scene-format.md)). Made from",
        "the program's help by `scripts/cli_reference.py`; a test keeps it current.",
        "",
        "```",
        "bubble [COMMAND] [options]",
        "```",
        "",
        "With no command: the viewer on the default scene, or, with no display, a headless render into",
        "`out/`. Exit status: 0 success, 1 runtime failure, 2 bad usage or input, 3 no suitable Vulkan",
        "device. Errors go to standard error as `bubble: error: ...`, warnings as `bubble: warning: ...`.",
        "",
        "| command | what it does |",
        "|---|---|",
    ]
    out += [f"| [`{name}`](#bubble-{name}) | {escape(text)} |" for name, text in commands]
    global_rows = sections(help_text(bubble, "info"))[2].get("global options", [])
    out += ["", "Every command takes these:", ""] + option_table(global_rows)

    def command_section(words, level):
        usage, description, options = sections(help_text(bubble, *words))
        out.extend(["", "#" * level + " bubble " + " ".join(words), "", "```", usage, "```", ""])
        if description:
            out.extend([description, ""])
        if options.get("options"):
            out.extend(option_table(options["options"]))
        return description

    for name, _ in commands:
        description = command_section([name], 2)
        if name == "film":  # its own subcommands, listed in its description
            for sub in re.findall(r"^  ([a-z]+)  ", description, re.M):
                command_section([name, sub], 3)
    return "\n".join(out) + "\n"


def main():
    if len(sys.argv) not in (2, 4) or (len(sys.argv) == 4 and sys.argv[2] != "--check"):
        sys.exit(__doc__)
    text = reference(sys.argv[1])
    if len(sys.argv) == 2:
        sys.stdout.write(text)
        return
    with open(sys.argv[3], encoding="utf-8") as f:
        if f.read() != text:
            sys.exit(f"{sys.argv[3]} is not what the program's help says: run "
                     f"scripts/cli_reference.py build/bubble > {sys.argv[3]}")


if __name__ == "__main__":
    main()
