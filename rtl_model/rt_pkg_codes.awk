# rt_pkg_codes.awk: the C header of the codes software shares with the
# accelerator, written from rtl_model/rtl/rt_pkg.sv at build time, so that the
# RTL's package is the one definition of each code:
#   awk -f rtl_model/rt_pkg_codes.awk rtl_model/rtl/rt_pkg.sv > rt_pkg_codes.h
# It reads the package's section between "BEGIN codes shared with software"
# and "END codes shared with software" and writes, in C preprocessor form:
#   localparam X = <number>;     ->  #define RT_PKG_X <number>u  (X in UPPER_SNAKE)
#   typedef enum ... {M = v} n;  ->  #define RT_PKG_N(X) X(NAME, v, "name", "note") ...
#                                    in code order; NAME is M without its first
#                                    CamelCase word in UPPER_SNAKE, "name" the
#                                    same in kebab-case (a command-line name),
#                                    "note" M's comment; RT_PKG_N_BITS, _COUNT
#   typedef struct packed {...} n;  ->  #define RT_PKG_N(X) X(field, lsb, bits, "note") ...
#                                    least significant field first;
#                                    RT_PKG_N_<FIELD>_LSB, _BITS; RT_PKG_N_BITS
# A line of the section it cannot read stops it with "rt_pkg.sv:LINE: ..." and
# exit status 1, so the build fails there.

function fail(msg) {
    printf "%s:%d: %s\n", FILENAME, FNR, msg > "/dev/stderr"
    failed = 1
    exit 1
}

# A number in SV notation (8, 2'd3, 32'h0000_3ff3, 1'b1), in decimal.
function number(s,    base, digits, i, c, v) {
    gsub(/_/, "", s)
    if (s ~ /^[0-9]+$/) return s + 0
    if (s !~ /^[0-9]*'[dhb][0-9a-fA-F]+$/) fail("not a number: " s)
    base = substr(s, index(s, "'") + 1, 1)
    digits = tolower(substr(s, index(s, "'") + 2))
    base = base == "h" ? 16 : base == "b" ? 2 : 10
    v = 0
    for (i = 1; i <= length(digits); i++) {
        c = index("0123456789abcdef", substr(digits, i, 1)) - 1
        if (c < 0 || c >= base) fail("not a digit of base " base ": " s)
        v = v * base + c
    }
    return v
}

# CamelCase or snake_case -> UPPER_SNAKE
function upper_snake(s) {
    s = s
    while (match(s, /[a-z0-9][A-Z]/))
        s = substr(s, 1, RSTART) "_" substr(s, RSTART + 1)
    return toupper(s)
}

# The bits of "logic", "logic [h:l]" or an enum type read above.
function type_bits(t,    hl) {
    gsub(/^[ \t]+|[ \t]+$/, "", t)
    if (t == "logic") return 1
    if (t ~ /^logic[ \t]*\[[0-9]+:[0-9]+\]$/) {
        sub(/^logic[ \t]*\[/, "", t); sub(/\]$/, "", t)
        split(t, hl, ":")
        return hl[1] - hl[2] + 1
    }
    if (t in enum_bits) return enum_bits[t]
    fail("a type this generator cannot size: " t)
}

# The text of a line's // comment, as a C string's contents.
function note(line) {
    if (!index(line, "//")) return ""
    line = substr(line, index(line, "//") + 2)
    gsub(/^[ \t]+|[ \t]+$/, "", line)
    gsub(/\\/, "\\\\", line); gsub(/"/, "\\\"", line)
    return line
}

function code(line) {
    if (index(line, "//")) line = substr(line, 1, index(line, "//") - 1)
    return line
}

BEGIN {
    print "/* rt_pkg_codes.h: written by rtl_model/rt_pkg_codes.awk from"
    print " * rtl_model/rtl/rt_pkg.sv at build time; do not edit (change rt_pkg.sv). */"
    print "#ifndef RT_PKG_CODES_H"
    print "#define RT_PKG_CODES_H"
}

/BEGIN codes shared with software/ { section = 1; next }
/END codes shared with software/ { section = 0; done = 1; next }
!section { next }

# localparam <type> Name = <number>;  (other localparams are not codes)
/^[ \t]*localparam[^=]*=[^;]*;/ {
    line = code($0)
    name = line; sub(/[ \t]*=.*/, "", name); sub(/.*[ \t]/, "", name)
    value = line; sub(/^[^=]*=[ \t]*/, "", value); sub(/[ \t]*;.*/, "", value)
    printf "#define RT_PKG_%s %su\n", upper_snake(name), number(value)
    next
}

/^[ \t]*typedef enum/ {
    kind = "enum"; n = 0; width = 0
    line = code($0)
    if (match(line, /\[[0-9]+:[0-9]+\]/)) {
        split(substr(line, RSTART + 1, RLENGTH - 2), hl, ":"); width = hl[1] - hl[2] + 1
    } else if (line ~ /enum[ \t]+logic[ \t]*\{/) width = 1
    else fail("an enum without a logic [h:l] base type")
    next
}
/^[ \t]*typedef struct packed/ { kind = "struct"; n = 0; next }

kind != "" && /^[ \t]*}/ {
    type = code($0); sub(/^[ \t]*}[ \t]*/, "", type); sub(/[ \t]*;.*/, "", type)
    T = upper_snake(type)
    if (n == 0) fail(type " has no members")
    if (kind == "enum") {
        enum_bits[type] = width
        printf "#define RT_PKG_%s(X)", T
        for (i = 0; i < n; i++) printf " \\\n    %s", item[i]
        printf "\n#define RT_PKG_%s_BITS %du\n#define RT_PKG_%s_COUNT %du\n", T, width, T, n
    } else {
        lsb = 0
        for (i = n - 1; i >= 0; i--) lsb += fbits[i]
        total = lsb
        printf "#define RT_PKG_%s(X)", T
        lsb = 0
        for (i = n - 1; i >= 0; i--) {
            printf " \\\n    X(%s, %d, %d, \"%s\")", fname[i], lsb, fbits[i], fnote[i]
            lsb += fbits[i]
        }
        printf "\n"
        lsb = 0
        for (i = n - 1; i >= 0; i--) {
            F = upper_snake(fname[i])
            printf "#define RT_PKG_%s_%s_LSB %du\n#define RT_PKG_%s_%s_BITS %du\n", T, F, lsb, T, F, fbits[i]
            lsb += fbits[i]
        }
        printf "#define RT_PKG_%s_BITS %du\n", T, total
    }
    kind = ""
    next
}

kind == "enum" && /=/ {
    line = code($0)
    member = line; sub(/[ \t]*=.*/, "", member); gsub(/[ \t]/, "", member)
    value = line; sub(/^[^=]*=[ \t]*/, "", value); sub(/[ \t,]*$/, "", value)
    if (member !~ /^[A-Z][a-z0-9]*[A-Z][A-Za-z0-9]*$/) fail("enum member " member " is not Prefix + Name")
    match(member, /^[A-Z][a-z0-9]*/)
    rest = substr(member, RLENGTH + 1)
    NAME = upper_snake(rest)
    kebab = tolower(NAME); gsub(/_/, "-", kebab)
    item[n++] = sprintf("X(%s, %d, \"%s\", \"%s\")", NAME, number(value), kebab, note($0))
    next
}

kind == "struct" && /;/ {
    line = code($0); sub(/[ \t]*;.*/, "", line); sub(/^[ \t]+/, "", line)
    field = line; sub(/.*[ \t]/, "", field)
    type = substr(line, 1, length(line) - length(field))
    fname[n] = field; fbits[n] = type_bits(type); fnote[n] = note($0); n++
    next
}

kind != "" && /[^ \t]/ && code($0) ~ /[^ \t]/ { fail("a line inside a typedef this generator cannot read") }

END {
    if (failed) exit 1
    if (!done) { printf "%s: no \"END codes shared with software\" line\n", FILENAME > "/dev/stderr"; exit 1 }
    print "#endif"
}
