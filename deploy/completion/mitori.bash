# bash completion for mitori (installed to share/bash-completion/completions/mitori).
# Verbs and options come from `mitori ... --help`, so they follow the program; topic names from
# `mitori topics` on the domain given on the line (or $MITORI_DOMAIN), as `ros2 topic` does.
_mitori_help_words() {
  # The subcommands and --options a `--help` text lists.
  "$@" --help 2>/dev/null | awk '
    /^Subcommands:/ { sub_ = 1; next }
    /^[A-Za-z].*:$/ { sub_ = 0 }
    sub_ && /^  [a-z]/ { print $1 }
    { for (i = 1; i <= NF; i++) if ($i ~ /^--?[a-z]/) { n = split($i, o, ","); for (j = 1; j <= n; j++) if (o[j] ~ /^-/) print o[j] } }'
}

_mitori() {
  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}
  local mitori=${COMP_WORDS[0]} cmd=() domain=() i
  # The verbs typed so far (words before the cursor that are not options), and any --domain.
  for ((i = 1; i < COMP_CWORD; i++)); do
    case "${COMP_WORDS[i]}" in
      --domain) domain=(--domain "${COMP_WORDS[i+1]}"); ((i++)) ;;
      -*) ;;
      *) [ ${#cmd[@]} -lt 2 ] && cmd+=("${COMP_WORDS[i]}") ;;
    esac
  done
  case "$prev" in
    -o|--output|--config|--dds-config|--qos-overrides|--log-file|--out)
      COMPREPLY=($(compgen -f -- "$cur")); return ;;
    --output-dir|--prefix|--log-dir|--bin-dir)
      COMPREPLY=($(compgen -d -- "$cur")); return ;;
  esac
  if [[ "$cur" == -* ]]; then
    COMPREPLY=($(compgen -W "$(_mitori_help_words "$mitori" "${cmd[@]}")" -- "$cur")); return
  fi
  case "${cmd[0]-}" in
    "") COMPREPLY=($(compgen -W "$(_mitori_help_words "$mitori")" -- "$cur")) ;;
    bag|deploy)
      if [ ${#cmd[@]} -lt 2 ]; then
        COMPREPLY=($(compgen -W "$(_mitori_help_words "$mitori" "${cmd[0]}")" -- "$cur"))
      else
        COMPREPLY=($(compgen -f -- "$cur"))
      fi ;;
    echo|hz|bw|info|pub|record)
      COMPREPLY=($(compgen -W "$("$mitori" topics --settle 0.5 --wait 0.5 "${domain[@]}" 2>/dev/null)" -- "$cur")) ;;
    *) COMPREPLY=($(compgen -f -- "$cur")) ;;
  esac
}
complete -o filenames -F _mitori mitori
