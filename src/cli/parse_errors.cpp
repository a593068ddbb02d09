#include "cli/parse_errors.h"

#include <algorithm>
#include <vector>

namespace zeta::cli {

namespace {

/// Suggestions this many edits away or fewer are offered; past it the names share too little.
constexpr std::size_t kMaxSuggestionDistance = 3;

/// The subcommand the command line names, if it names one of @a app's.
const CLI::App*
commandOf(const CLI::App& app, int argc, const char* const* argv)
{
    for (int k = 1; k < argc; ++k) {
        for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
            if (sub->get_name() == argv[k]) return sub;
        }
    }
    return nullptr;
}

/// Every spelling of @a cmd's options: "--step", "-o", ...
std::vector<std::string>
optionNames(const CLI::App& cmd)
{
    std::vector<std::string> names;
    for (const CLI::Option* o : cmd.get_options()) {
        for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
        for (const std::string& s : o->get_snames()) names.push_back("-" + s);
    }
    return names;
}

/// The nearest of @a names to @a word, or "" when none is near. A single-dash spelling of a
/// long option (vdb_render's `-res`) is always its long option.
std::string
nearest(const std::string& word, const std::vector<std::string>& names)
{
    if (word.size() > 2 && word[0] == '-' && word[1] != '-') {
        const std::string doubled = "-" + word;
        if (std::find(names.begin(), names.end(), doubled) != names.end()) return doubled;
    }
    std::string best;
    std::size_t bestDistance = kMaxSuggestionDistance + 1;
    for (const std::string& n : names) {
        const std::size_t d = editDistance(word, n);
        if (d < bestDistance) best = n, bestDistance = d;
    }
    return best;
}

/// The first argument CLI11 left over: the one it did not expect.
std::string
firstUnexpected(const CLI::App& app, const CLI::App* cmd)
{
    for (const CLI::App* a : {cmd, &app}) {
        if (!a) continue;
        const std::vector<std::string> rest = a->remaining();
        if (!rest.empty()) return rest.front();
    }
    return "";
}

} // namespace

std::string
emptyValueError(const CLI::App& app)
{
    for (const CLI::Option* o : app.get_options()) {
        // A flag takes no value: its results are CLI11's own.
        if (o->get_expected_min() == 0) continue;
        for (const std::string& value : o->results()) {
            if (value.empty()) return o->get_name() + " '': an empty value (give one, or leave the option out)";
        }
    }
    for (const CLI::App* sub : app.get_subcommands()) {
        const std::string error = emptyValueError(*sub);
        if (!error.empty()) return error;
    }
    return "";
}

std::size_t
editDistance(const std::string& a, const std::string& b)
{
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = up;
        }
    }
    return row[b.size()];
}

std::string
explainParseError(const CLI::App& app, const CLI::ParseError& error, int argc, const char* const* argv)
{
    const CLI::App* cmd = commandOf(app, argc, argv);
    const std::string help = cmd ? "see zeta " + cmd->get_name() + " --help" : "see zeta --help";
    std::vector<std::string> commands;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
        commands.push_back(sub->get_name());
    }
    if (!cmd) {
        // No command, or a misspelt one: the first word that is not an option.
        for (int k = 1; k < argc; ++k) {
            const std::string word = argv[k];
            if (word.empty() || word[0] == '-') continue;
            const std::string guess = nearest(word, commands);
            return "unknown command " + word + (guess.empty() ? "" : " (did you mean " + guess + "?)") + "; " + help;
        }
        std::string list;
        for (const std::string& c : commands) list += (list.empty() ? "" : ", ") + c;
        return "give a subcommand: " + list + "; " + help;
    }
    if (dynamic_cast<const CLI::ExtrasError*>(&error)) {
        const std::string word = firstUnexpected(app, cmd);
        if (!word.empty() && word[0] == '-') {
            const std::string guess = nearest(word.substr(0, word.find('=')), optionNames(*cmd));
            return "unknown option " + word + (guess.empty() ? "" : " (did you mean " + guess + "?)") + "; " + help;
        }
        if (!word.empty()) return "unexpected argument " + word + "; " + help;
    }
    return std::string(error.what()) + "; " + help;
}

} // namespace zeta::cli
