# check_random_draws.awk: the analysis behind check_random_draws.sh (read that script's header first).
# POSIX awk (runs under mawk, Debian's default awk, and gawk). Input: the C++ files to check. Output: one line per
# statement with two or more random draws, "file:line: statement". Exit status 1 if there is one, 0 if not.
#
# Stages, all in END once every file is read:
#  1. clean: comments, string and character literals (raw strings too) and preprocessor lines become blanks, so
#     that nothing in them counts; line numbers are kept.
#  2. segment: the cleaned text is cut into statements, across lines: at ';', at the braces of blocks (function,
#     lambda, class and control bodies; braces of initialisers stay inside their statement) and after the
#     parenthesised head of if/for/while/switch/catch (so `if (u(rng) < p) x = u(rng);` is two statements: the
#     condition is sequenced before the body).
#  3. engines: the names declared with a standard random engine type (std::mt19937_64 rng, std::mt19937& gen,
#     a member engine_; aliases by using/typedef; template parameters named like Rng/URBG/Engine/Generator).
#     A parameter or local is an engine in its body only; a member or namespace-scope engine everywhere.
#  4. drawers: lambdas and functions that draw from an engine declared outside their own body (e.g. a lambda
#     capturing rng, GaussianNoise::next drawing from its member engine), and lambdas that call a drawer defined
#     outside them, to a fixed point. A lambda counts in the block it is defined in, a function in its file, and
#     in every file if that is a header. A function with an engine parameter is not a drawer: its calls pass the
#     engine and count as draws by that. Not followed: a function that draws only by calling another function
#     (ImuEmulator::reset calling GaussianNoise::next; else every method named reset would be a drawer).
#  5. count, per statement: engine passed as an argument (u(rng), randomVector(rng, 1.0), std::shuffle(b, e, g)),
#     engine called (engine_()), drawer called (rv(), noise_.next(0.1)).

function is_ident_char(c) { return c ~ /[A-Za-z0-9_]/ }

function rtrim(s) { sub(/[ \t\n]+$/, "", s); return s }
function ltrim(s) { sub(/^[ \t\n]+/, "", s); return s }
function squeeze(s) { gsub(/[ \t\n]+/, " ", s); return ltrim(rtrim(s)) }

# ---- stage 1: clean one file (its raw lines RAW[f, 1..NL[f]]) into CL[f, i] ----
function clean(f,    i, line, out, n, j, c, c2, state, delim, cont, prev_ident, num_tok, k, t) {
  state = "code"  # code, block, raw (raw string); strings and chars never span lines
  cont = 0        # previous line was a preprocessor line ending in a backslash
  for (i = 1; i <= NL[f]; i++) {
    line = RAW[f, i]
    if (cont) { cont = (line ~ /\\$/); CL[f, i] = ""; continue }
    if (state == "code" && line ~ /^[ \t]*#/) { cont = (line ~ /\\$/); CL[f, i] = ""; continue }
    out = ""; n = length(line); j = 1; num_tok = 0
    while (j <= n) {
      c = substr(line, j, 1)
      if (state == "block") {
        k = index(substr(line, j), "*/")
        if (k == 0) { j = n + 1 } else { j += k + 1; state = "code"; out = out " " }
        continue
      }
      if (state == "raw") {
        k = index(substr(line, j), ")" delim "\"")
        if (k == 0) { j = n + 1 } else { j += k + length(delim) + 1; state = "code"; out = out "\"\"" }
        continue
      }
      c2 = substr(line, j, 2)
      if (c2 == "//") { j = n + 1; continue }
      if (c2 == "/*") { state = "block"; j += 2; continue }
      if (c == "\"") {
        # A raw string: R"delim( ... )delim", the R possibly after u8, u, U or L.
        if (j > 1 && substr(line, j - 1, 1) == "R" && (j == 2 || !is_ident_char(substr(line, j - 2, 1)) ||
            substr(line, j - 3, 2) == "u8" || substr(line, j - 2, 1) ~ /[uUL]/)) {
          k = index(substr(line, j + 1), "(")
          delim = substr(line, j + 1, k - 1)
          out = substr(out, 1, length(out) - 1)  # the R
          state = "raw"; j += k + 1; continue
        }
        # An ordinary string: skip to the closing quote, over escapes.
        j++
        while (j <= n) {
          t = substr(line, j, 1)
          if (t == "\\") { j += 2; continue }
          if (t == "\"") break
          j++
        }
        j++; out = out "\"\""; num_tok = 0; continue
      }
      if (c == "'") {
        if (num_tok) { j++; continue }  # a digit separator: 1'000'000
        j++
        while (j <= n) {
          t = substr(line, j, 1)
          if (t == "\\") { j += 2; continue }
          if (t == "'") break
          j++
        }
        j++; out = out "0"; continue
      }
      if (is_ident_char(c)) {
        if (!prev_ident) num_tok = (c ~ /[0-9]/)
        prev_ident = 1
      } else if (c == "." && num_tok) {
        prev_ident = 1
      } else {
        prev_ident = 0; num_tok = 0
      }
      out = out c; j++
    }
    CL[f, i] = out
  }
}

# ---- stage 2: segmentation ----
# Statements: ST_TEXT[f, k], ST_LINE[f, k], ST_BLOCKS[f, k] (ids of the enclosing block braces, outer first, space
# separated), ST_HDR[f, k] (the id of the block this statement is the head of, or 0). Blocks: B_NAME[b] (the lambda
# or function the block is the body of, "" if none), B_PARAMS[b] (the text to check for an engine parameter),
# B_PARENT[b] (the block the head is in, 0 at file scope), B_FILE[b].

function emit(f, hdr,    t, k) {
  t = squeeze(stmt)
  if (t != "") {
    k = ++NS[f]
    ST_TEXT[f, k] = t; ST_LINE[f, k] = stmt_line; ST_BLOCKS[f, k] = block_list(); ST_HDR[f, k] = hdr
  }
  stmt = ""; stmt_line = 0
}

function block_list(    s, d) {
  s = ""
  for (d = 1; d <= depth; d++) if (btype[d] == "B") s = s (s == "" ? "" : " ") bid[d]
  return s
}

function innermost_block(    d) {
  for (d = depth; d >= 1; d--) if (btype[d] == "B") return bid[d]
  return 0
}

# Is the '{' after statement text s the brace of a block (1) or of an initialiser (0)?
function is_block_brace(s,    c, w) {
  s = rtrim(s)
  if (s == "") return 1
  c = substr(s, length(s), 1)
  if (c ~ /[\])"};:]/ || c == ")") return 1
  if (match(s, /\)[ A-Za-z_]*->[^()=;,]*$/)) return 1  # trailing return type: [&]() -> Eigen::Vector3d {
  w = s
  if (match(w, /[A-Za-z_][A-Za-z0-9_]*$/)) {
    w = substr(w, RSTART)
    if (w ~ /^(else|do|try|mutable|const|noexcept|override|final)$/) return 1
  }
  if (s ~ /(^|[^A-Za-z0-9_])(namespace|class|struct|union|enum)([^A-Za-z0-9_]|$)/ && s !~ /=/) return 1
  return 0
}

# What the block after head s is the body of: sets HEAD_KIND ("lambda", "function", or "" for the rest: classes,
# namespaces, control statements' bodies, bare blocks), HEAD_NAME (the lambda's or function's name; "" if it has
# none, e.g. a lambda passed to a call, or is a macro, e.g. TEST(Suite, Name)) and HEAD_PARAMS (the text in which
# an engine parameter would make it no drawer).
function head_of(s,    t, k, d, c, before, name) {
  HEAD_NAME = ""; HEAD_PARAMS = ""; HEAD_KIND = ""
  t = rtrim(s)
  # A constructor's initialiser list is no part of its head: Foo(int a) : a_(a), b_{a} {
  d = 0
  for (k = 1; k <= length(t); k++) {
    c = substr(t, k, 1)
    if (c == "(" || c == "[" || c == "{") d++
    else if (c == ")" || c == "]" || c == "}") d--
    else if (c == ":" && d == 0 && substr(t, k + 1, 1) != ":" && substr(t, k - 1, 1) != ":" &&
             rtrim(substr(t, 1, k - 1)) ~ /(\)|noexcept)$/) { t = rtrim(substr(t, 1, k - 1)); break }
  }
  while (match(t, /[ \t\n]*(const|noexcept|override|final|mutable)$/)) t = rtrim(substr(t, 1, RSTART - 1))
  if (match(t, /\)[ \t\n]*->[^()]*$/)) t = substr(t, 1, RSTART)  # a trailing return type
  c = substr(t, length(t), 1)
  if (c == "]") {  # a lambda without parameters: [&] {
    HEAD_KIND = "lambda"; HEAD_NAME = lambda_name(t); return
  }
  if (c != ")") return
  k = matching_open(t, length(t), "(", ")")
  if (k < 1) return
  before = rtrim(substr(t, 1, k - 1))
  if (substr(before, length(before), 1) == "]") {  # a lambda: [&](int i) {
    HEAD_KIND = "lambda"; HEAD_NAME = lambda_name(before); HEAD_PARAMS = substr(t, k); return
  }
  HEAD_KIND = "function"; HEAD_PARAMS = t
  if (!match(before, /[A-Za-z_][A-Za-z0-9_]*$/)) return  # operator()(...)
  name = substr(before, RSTART)
  if (name ~ /^(if|for|while|switch|catch|return|sizeof|decltype|alignas|noexcept|requires|operator|main)$/) return
  if (name ~ /^[A-Z0-9_]+$/) return  # a macro: TEST(Suite, Name) {
  HEAD_NAME = name
}

# The position of the open bracket matching the close bracket at position k of s, 0 if none.
function matching_open(s, k, opening, closing,    d, c) {
  d = 0
  for (; k >= 1; k--) {
    c = substr(s, k, 1)
    if (c == closing) d++
    else if (c == opening) { d--; if (d == 0) return k }
  }
  return 0
}

# The name of the lambda whose captures end text t ("name = [&]"), "" if it is not assigned to a name.
function lambda_name(t,    k) {
  k = matching_open(t, length(t), "[", "]")
  if (k < 1) return ""
  t = rtrim(substr(t, 1, k - 1))
  if (substr(t, length(t), 1) != "=" || substr(t, length(t) - 1, 1) ~ /[=!<>+*\/%&|^-]/) return ""
  t = rtrim(substr(t, 1, length(t) - 1))
  if (!match(t, /[A-Za-z_][A-Za-z0-9_]*$/)) return ""
  return substr(t, RSTART)
}

function segment(f,    i, line, n, j, c, word, pending, b) {
  NS[f] = 0; depth = 0; pd = 0; nctl = 0; stmt = ""; stmt_line = 0; word = ""; pending = 0
  for (i = 1; i <= NL[f]; i++) {
    line = CL[f, i] " "
    n = length(line)
    for (j = 1; j <= n; j++) {
      c = substr(line, j, 1)
      if (c ~ /[A-Za-z0-9_]/) { word = word c }
      else if (word != "") {
        if (word ~ /^(if|for|while|switch|catch)$/) pending = 1
        else if (word != "constexpr") pending = 0
        word = ""
      }
      if (c == " " || c == "\t") { if (stmt != "") stmt = stmt " "; continue }
      if (stmt_line == 0) stmt_line = i
      if (c == ";") { emit(f, 0); pending = 0; continue }
      # An access specifier is no part of the declaration after it (the line reported is the declaration's).
      if (c == ":" && stmt ~ /^(public|protected|private) ?$/ && substr(line, j + 1, 1) != ":") {
        stmt = ""; stmt_line = 0; continue
      }
      if (c == "(") {
        if (pending) { ctl[++nctl] = pd; pending = 0 }
        pd++; stmt = stmt c; continue
      }
      if (c != "(" && !(c ~ /[A-Za-z0-9_]/)) pending = 0
      if (c == ")") {
        pd--; stmt = stmt c
        if (nctl > 0 && pd == ctl[nctl]) { nctl--; emit(f, 0) }
        continue
      }
      if (c == "{") {
        depth++; bparen[depth] = pd; bctl[depth] = nctl
        if (is_block_brace(stmt)) {
          b = ++NB; btype[depth] = "B"; bid[depth] = b
          head_of(stmt)
          B_NAME[b] = HEAD_NAME; B_PARAMS[b] = HEAD_PARAMS; B_KIND[b] = HEAD_KIND; B_FILE[b] = f; B_LINE[b] = i
          depth--; B_PARENT[b] = innermost_block(); depth++
          emit(f, b)
        } else {
          btype[depth] = "I"; stmt = stmt c
        }
        continue
      }
      if (c == "}") {
        if (depth == 0) { stmt = stmt c; continue }  # unbalanced (a macro's half): keep going
        if (btype[depth] == "B") { emit(f, 0) } else { stmt = stmt c }
        pd = bparen[depth]; nctl = bctl[depth]; depth--
        continue
      }
      stmt = stmt c
    }
  }
  emit(f, 0)
}

# ---- stage 3: engines ----
function is_header(f) { return FILES[f] ~ /\.(h|hh|hpp|hxx|ipp|inl|tpp)$/ }

# The index of the first whole-word occurrence of w in s at or after from, 0 if none.
function find_word(s, w, from,    k, rest, before, after) {
  while (1) {
    rest = substr(s, from)
    k = index(rest, w)
    if (k == 0) return 0
    k += from - 1
    before = (k > 1) ? substr(s, k - 1, 1) : " "
    after = substr(s, k + length(w), 1)
    if (!is_ident_char(before) && !is_ident_char(after)) return k
    from = k + 1
  }
}

function has_engine_type(s,    t) {
  for (t in ENGINE_TYPE) if (find_word(s, t, 1)) return 1
  return 0
}

function collect_engine_types(    f, k, s, name) {
  split("mt19937 mt19937_64 default_random_engine minstd_rand minstd_rand0 ranlux24 ranlux48 ranlux24_base " \
        "ranlux48_base knuth_b random_device mersenne_twister_engine linear_congruential_engine " \
        "subtract_with_carry_engine discard_block_engine independent_bits_engine shuffle_order_engine", STD, " ")
  for (k in STD) ENGINE_TYPE[STD[k]] = 1
  # Template parameters named like engines, and aliases (to a fixed point: an alias of an alias).
  for (f = 1; f <= NF_FILES; f++) for (k = 1; k <= NS[f]; k++) {
    s = ST_TEXT[f, k]
    while (match(s, /(class|typename) [A-Za-z_][A-Za-z0-9_]*/)) {
      name = substr(s, RSTART, RLENGTH); sub(/^(class|typename) /, "", name)
      if (name ~ /([Rr]ng|RNG|[Uu]rbg|URBG|Engine|Generator)$/ || name == "Gen") ENGINE_TYPE[name] = 1
      s = substr(s, RSTART + RLENGTH)
    }
  }
  changed = 1
  while (changed) {
    changed = 0
    for (f = 1; f <= NF_FILES; f++) for (k = 1; k <= NS[f]; k++) {
      s = ST_TEXT[f, k]
      if (match(s, /^(using|typedef) /) && has_engine_type(s)) {
        if (s ~ /^using /) { name = s; sub(/^using /, "", name); sub(/[ =].*$/, "", name) }
        else { name = s; sub(/.* /, "", name) }
        if (name ~ /^[A-Za-z_][A-Za-z0-9_]*$/ && !(name in ENGINE_TYPE)) { ENGINE_TYPE[name] = 1; changed = 1 }
      }
    }
  }
}

# Is block b inside a function or lambda body (or b itself one)?
function function_local(b) {
  while (b > 0) {
    if (B_KIND[b] == "function" || B_KIND[b] == "lambda") return 1
    b = B_PARENT[b]
  }
  return 0
}

# Engine name declared in block blk (0: file scope): in DECL[blk, name]; a parameter or local of a function or
# lambda is an engine in that body only (LOCAL_NAMES[blk]), a member or a namespace-scope engine everywhere
# (ENGINE_GLOBAL; a member is used in methods defined outside its class, and in other files).
function declare_engine(f, k, blk, name, t) {
  DECL[blk, name] = 1
  if (function_local(blk)) LOCAL_NAMES[blk] = LOCAL_NAMES[blk] " " name
  else ENGINE_GLOBAL[name] = 1
  if (DEBUG) printf "engine %s (%s) declared at %s:%d\n", name, function_local(blk) ? "local" : "global", FILES[f],
                    ST_LINE[f, k] > "/dev/stderr"
}

# Record the engines statement k of file f declares.
function collect_engine_names(f, k,    s, t, p, rest, c, d, name, blk, t2) {
  s = ST_TEXT[f, k]
  blk = ST_HDR[f, k] ? ST_HDR[f, k] : last_word(ST_BLOCKS[f, k])
  if (blk == "") blk = 0
  for (t in ENGINE_TYPE) {
    p = 1
    while ((p = find_word(s, t, p)) > 0) {
      rest = substr(s, p + length(t))
      if (substr(rest, 1, 1) == "<") {  # template arguments of the engine templates
        d = 0
        for (c = 1; c <= length(rest); c++) {
          if (substr(rest, c, 1) == "<") d++
          else if (substr(rest, c, 1) == ">") { d--; if (d == 0) break }
        }
        rest = substr(rest, c + 1)
      }
      # The declarators: std::mt19937_64 a(1), &b = a, c;
      while (match(rest, /^[ &*]*(const[ &*]+)?[ &*]*[A-Za-z_][A-Za-z0-9_]*/)) {
        name = substr(rest, 1, RLENGTH); sub(/^.*[^A-Za-z0-9_]/, "", name)
        rest = ltrim(substr(rest, RLENGTH + 1))
        c = substr(rest, 1, 1)
        if (name == "const" || name == "operator" || !(c == "" || c ~ /[;,(){}=\[]/)) break
        declare_engine(f, k, blk, name)
        # Past the initialiser (balanced brackets, up to a ',' outside them) to the next declarator, if any.
        d = 0
        for (c = 1; c <= length(rest); c++) {
          t2 = substr(rest, c, 1)
          if (t2 ~ /[({\[]/) d++
          else if (t2 ~ /[)}\]]/) { d--; if (d < 0) break }
          else if (t2 == "," && d == 0) break
        }
        if (substr(rest, c, 1) != ",") break
        rest = substr(rest, c + 1)
      }
      p++
    }
  }
  # auto name = std::mt19937_64(seed);
  rest = s
  while (match(rest, /[A-Za-z_][A-Za-z0-9_]* = (std::)?[A-Za-z_][A-Za-z0-9_]*[({]/)) {
    name = substr(rest, RSTART, RLENGTH); t = name
    sub(/ .*/, "", name); sub(/^[^=]*= (std::)?/, "", t); sub(/[({]$/, "", t)
    if (t in ENGINE_TYPE) declare_engine(f, k, blk, name)
    rest = substr(rest, RSTART + RLENGTH)
  }
}

function last_word(s) { sub(/^.* /, "", s); return s }

# ---- stages 4 and 5: draws ----
# Count the draws in statement k of file f. With mark = 1, make drawers of the enclosing lambdas and functions
# the draws reach out of. Returns the count.
function count_draws(f, k, mark,    s, nb, blocks, count, p, e, before, after, q, d, parent, found, i, j, m, names,
                     cand, nd, dnames) {
  s = ST_TEXT[f, k]
  nb = split(ST_BLOCKS[f, k], blocks, " ")
  count = 0
  # The engines in scope: members and namespace-scope ones, and those of the enclosing bodies.
  split("", cand)
  for (e in ENGINE_GLOBAL) cand[e] = 1
  for (i = 1; i <= nb; i++) if (blocks[i] in LOCAL_NAMES) {
    m = split(LOCAL_NAMES[blocks[i]], names, " ")
    for (j = 1; j <= m; j++) cand[names[j]] = 1
  }
  for (e in cand) {
    p = 1
    while ((p = find_word(s, e, p)) > 0) {
      before = rtrim(substr(s, 1, p - 1))
      # a member: fixture.rng, this->rng_
      while (match(before, /[A-Za-z_][A-Za-z0-9_]*[ ]*(\.|->)$/)) before = rtrim(substr(before, 1, RSTART - 1))
      sub(/[&*]$/, "", before); before = rtrim(before)
      after = ltrim(substr(s, p + length(e)))
      if ((before ~ /[(,{]$/ && after ~ /^[,)}]/) || after ~ /^\( ?\)/) {
        count++
        if (mark) mark_owners(f, blocks, nb, "e", e, 0)
      }
      p++
    }
  }
  # Over a copy of the names: mark_owners adds to them.
  nd = split(DRAWER_NAMES, dnames, " ")
  for (m = 1; m <= nd; m++) {
    d = dnames[m]
    p = 1
    while ((p = find_word(s, d, p)) > 0) {
      q = p; p++
      if (!match(substr(s, q + length(d)), /^ ?\(/)) continue
      if (q > 5 && substr(s, q - 5, 5) == "std::") continue
      if (ST_HDR[f, k] && B_NAME[ST_HDR[f, k]] == d) continue  # its own definition
      # In scope: a function of this file, a lambda of an enclosing block, a function of a header.
      found = 0
      if ((f, d, 0) in DRAWER_AT) { found = 1; parent = 0 }
      for (i = nb; i >= 1 && !found; i--) if ((f, d, blocks[i]) in DRAWER_AT) { found = 1; parent = blocks[i] }
      if (!found && (d in DRAWER_GLOBAL)) { found = 1; parent = -1 }
      if (!found) continue
      count++
      if (mark) mark_owners(f, blocks, nb, "d", d, parent)
    }
  }
  return count
}

# The lambdas and functions enclosing a draw that reaches out of them become drawers: a draw from engine e
# declared outside the body, or a call of a drawer defined outside it (its parent block not within the body).
function mark_owners(f, blocks, nb, kind, name, parent,    i, j, inside, b, scope) {
  for (i = 1; i <= nb; i++) {
    b = blocks[i]
    if (B_NAME[b] == "" || has_engine_type(B_PARAMS[b])) continue
    # A function is a drawer by its own draws only (GaussianNoise::next), not by calling one: else any method
    # that calls one (ImuEmulator::reset), and every method of that name in the tree, would be.
    if (kind == "d" && B_KIND[b] == "function") continue
    inside = 0
    for (j = i; j <= nb; j++) {
      if (kind == "e" && ((blocks[j], name) in DECL)) inside = 1
      if (kind == "d" && blocks[j] == parent) inside = 1
    }
    if (inside) continue
    # A lambda is called in the block it is defined in, a function (or method) anywhere in its file, and
    # anywhere at all if the file is a header.
    scope = (B_KIND[b] == "lambda") ? B_PARENT[b] : 0
    if (!((f, B_NAME[b], scope) in DRAWER_AT)) {
      DRAWER_AT[f, B_NAME[b], scope] = 1; changed = 1
      if (!(B_NAME[b] in DRAWER_ANY)) { DRAWER_ANY[B_NAME[b]] = 1; DRAWER_NAMES = DRAWER_NAMES " " B_NAME[b] }
      if (B_KIND[b] == "function" && is_header(f)) DRAWER_GLOBAL[B_NAME[b]] = 1
      if (DEBUG) printf "drawer %s (%s) at %s:%d\n", B_NAME[b], B_KIND[b], FILES[f], B_LINE[b] > "/dev/stderr"
    }
  }
}

BEGIN {
  NF_FILES = 0; DRAWER_NAMES = ""
  split("", ENGINE_TYPE); split("", ENGINE_GLOBAL); split("", LOCAL_NAMES); split("", DECL)
  split("", DRAWER_AT); split("", DRAWER_ANY); split("", DRAWER_GLOBAL)
}

{
  if (FNR == 1) { FILES[++NF_FILES] = FILENAME }
  RAW[NF_FILES, FNR] = $0; NL[NF_FILES] = FNR
}

END {
  for (fi = 1; fi <= NF_FILES; fi++) { clean(fi); segment(fi) }
  collect_engine_types()
  for (fi = 1; fi <= NF_FILES; fi++) for (ki = 1; ki <= NS[fi]; ki++) collect_engine_names(fi, ki)
  changed = 1
  for (round = 0; changed && round < 10; round++) {
    changed = 0
    for (fi = 1; fi <= NF_FILES; fi++) for (ki = 1; ki <= NS[fi]; ki++) count_draws(fi, ki, 1)
  }
  bad = 0
  for (fi = 1; fi <= NF_FILES; fi++) for (ki = 1; ki <= NS[fi]; ki++) {
    if (count_draws(fi, ki, 0) >= 2) {
      text = ST_TEXT[fi, ki]
      if (length(text) > 400) text = substr(text, 1, 400) " ..."
      printf "%s:%d: %s\n", FILES[fi], ST_LINE[fi, ki], text
      bad++
    }
  }
  exit bad > 0 ? 1 : 0
}
